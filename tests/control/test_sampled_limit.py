"""The sampled-data (zero-order hold) stability limit of the adaptive laws (issue 16)."""

import numpy as np
import pytest
from scipy.linalg import expm

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, adaptive_matched_controller, as_controller
from prr_experiments.control.sampled_limit import (
    gamma_limit,
    lightest_joint_mass,
    velocity_gain,
    zoh_ratios,
)
from prr_experiments.sim import (
    SensorSettings,
    SimSettings,
    reference_samples,
    sample_times,
    simulate,
)


def _spectral_radius(velocity, position, lam, period, mass):
    """Largest |pole| of the exactly discretized loop m e_ddot = F_k, F_k = -(K_v + m Lambda)
    e_dot_k - K_p e_k, from the matrix exponential (independent of the closed form)."""
    continuous = np.zeros((3, 3))
    continuous[0, 1] = 1.0
    continuous[1, 2] = 1.0 / mass  # the held force is the third state
    transition = expm(continuous * period)
    phi, hold = transition[:2, :2], transition[:2, 2]
    closed = phi - np.outer(hold, [position, velocity + mass * lam])
    return np.max(np.abs(np.linalg.eigvals(closed)))


def test_the_closed_form_limit_is_where_a_pole_leaves_the_unit_circle():
    rng = np.random.default_rng(2)
    period, mass = 1e-4, 22.5
    checked = 0
    for _ in range(2000):
        velocity = 10 ** rng.uniform(0, 6)
        position = 10 ** rng.uniform(0, 9)
        lam = 10 ** rng.uniform(-2, 4)
        ratios = zoh_ratios(velocity, position, lam, period, mass)
        if min(abs(r - 1) for r in ratios) < 1e-6:
            continue  # on the boundary itself: rounding decides
        radius = _spectral_radius(velocity, position, lam, period, mass)
        assert (radius < 1) == (max(ratios) < 1), (velocity, position, lam, ratios, radius)
        checked += 1
    assert checked > 1900


def test_gamma_limit_inverts_the_velocity_ratio():
    gains = dict(K_r=18.0, K_e=5e4, Lambda=0.04, K_C=1.5)
    gamma = gamma_limit(**gains, period=1e-4, mass=22.5, fraction=0.7)
    ratio, _ = zoh_ratios(velocity_gain(Gamma=gamma, **gains), 18.0 * 0.04 + 5e4, 0.04, 1e-4, 22.5)
    assert ratio == pytest.approx(0.7, rel=1e-12)


def test_the_lightest_mode_is_the_slider_plus_a_little(robot):
    # H = m_s,eff I + (links and platform, positive semi-definite), so its smallest
    # eigenvalue is at least the slider's effective mass (22.13 kg), and on the paper's move
    # only slightly more.
    references = reference_samples(tr.paper(), sample_times(0.03, 1000.0))
    mass = lightest_joint_mass(robot, references)
    assert robot.theta[4] <= mass < 1.03 * robot.theta[4]


def _k_e_at(ratio, mass, period, K_r=18.0, Gamma=1.03, Lambda=0.04, K_C=1.0):
    """The K_e that puts the A-S velocity gain at ``ratio`` of the limit."""
    target = 2.0 * ratio * mass / period - mass * Lambda
    return (target - K_r * (1 + Gamma)) / (Gamma * K_C) - K_r * Lambda


@pytest.mark.parametrize(
    ("rate", "velocity", "ratio", "matched"),
    [
        (10_000.0, "exact", 0.95, False),
        (10_000.0, "exact", 1.05, False),
        (5_000.0, "difference", 0.95, False),
        (5_000.0, "difference", 1.05, False),
        # The matched plain adaptive controller has A-S's velocity gain, so A-S's limit.
        (10_000.0, "exact", 0.95, True),
        (10_000.0, "exact", 1.05, True),
    ],
)
def test_the_limit_on_both_sides_by_simulation(robot, rate, velocity, ratio, matched):
    """Just inside the limit the paper's move stays bounded; just outside it diverges."""
    references = reference_samples(tr.paper(), sample_times(0.13, rate))
    # Inside: the mass where it is smallest along the move; outside: where it is largest.
    masses = [
        lightest_joint_mass(robot, references[k : k + 1]) for k in range(0, len(references), 25)
    ]
    mass = min(masses) if ratio < 1 else max(masses)
    assert max(masses) < 1.01 * min(masses)
    K_e = _k_e_at(ratio, mass, 1.0 / rate)
    make = adaptive_matched_controller if matched else as_controller
    controller = make(robot, rate, K_e=K_e, estimator=EstimatorSettings(mode="none"))
    settings = SimSettings(rate, settle_time=0.1, sensor=SensorSettings(velocity=velocity))
    result = simulate(robot, controller, tr.paper(), settings)
    if ratio < 1:
        assert result.status == "completed", result.reason
        assert np.max(np.abs(result.pose_error[:, :2])) < 1e-3
    else:
        assert result.status == "diverged", result.status
