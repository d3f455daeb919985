"""Each law's linearized feedback (``control/linearized_laws.py`` and the laws' own): it
predicts the compiled controller's forces, its upper limit is its Nyquist scale, and on the
paper's move the loop stays bounded just inside its numerical limit and diverges just
outside."""

import math

import numpy as np
import pytest
from omegaconf import OmegaConf
from scipy.optimize import brentq

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, as_controller, pd_controller
from prr_experiments.control.linear_feedback import LINEARIZATIONS, OperatingPoint, linearize
from prr_experiments.control.sampled_stability import (
    is_stable,
    limit_ratio,
    limit_scale,
    nyquist_ratio,
    operating_points,
)
from prr_experiments.experiment import build_experiment, load_config
from prr_experiments.sim import SimSettings, reference_samples, sample_times, simulate
from prr_experiments.tuning.search_spaces import SEARCH_SPACES

#: Every registered linearization, and the A-S options that change it.
CASES = [(kind, []) for kind in sorted(LINEARIZATIONS)] + [
    ("as", ["controller.variant=lyapunov"]),
    ("as", ["controller.accel_estimate=filtered_difference", "controller.accel_filter_rate=3000"]),
    ("contouring", ["controller.base=pd"]),
]
POSE = np.array([0.012, -0.006, math.radians(35)])


def _built(kind, overrides):
    """The controller of ``controller=<kind>`` without adaptation, and its settings."""
    config = load_config([f"controller={kind}", "estimator=none", *overrides])
    settings = OmegaConf.to_container(config.controller)
    settings.pop("name")
    return build_experiment(config).controller, settings


def _predicted(feedback, point, errors, rates):
    """The linearized law's forces for a sequence of errors, its states from rest."""
    force = feedback.force_matrix(point.model_inertia)
    states = feedback.states
    x = np.zeros(states.count)
    forces = []
    for e, e_dot in zip(errors, rates, strict=True):
        forces.append(-force @ np.concatenate((e, e_dot, x)))
        x = states.transition @ x + states.from_error @ e + states.from_rate @ e_dot
    return np.array(forces)


@pytest.mark.parametrize(("kind", "overrides"), CASES)
def test_the_linearization_predicts_the_compiled_controllers_forces(kind, overrides):
    """At rest at a pose, with small errors (no adaptation), the controller's forces are the
    linearization's within 1e-5 of their size. What it leaves out: the model's viscous
    friction ``f_v (u - q_d_dot)`` (1.3e-4 kg/s against A-S's 89 N s/m: 1.6e-6 of the force)
    and ``C(q, q_dot) u`` (quadratic in the errors: 2e-7 here)."""
    controller, settings = _built(kind, overrides)
    model = controller.model
    reference = np.concatenate((POSE, np.zeros(6)))
    (point,) = operating_points(
        model, model, reference[None], controller.control_period, controller.params.theta_nominal
    )
    feedback = linearize(kind, settings, point)
    rng = np.random.default_rng(4)
    errors = np.vstack((np.zeros(3), rng.normal(size=(40, 3)) * 1e-8))
    rates = np.vstack((np.zeros(3), rng.normal(size=(40, 3)) * 1e-6))
    state = controller.initial_state(POSE)
    q_d = model.inverse_kinematics(POSE)
    forces = [
        controller.step(state, reference, q_d + e, e_dot).force.copy()
        for e, e_dot in zip(errors, rates, strict=True)
    ]
    predicted = _predicted(feedback, point, errors, rates)
    scale = np.max(np.abs(predicted))
    assert scale > 0
    np.testing.assert_allclose(forces, predicted, rtol=0, atol=1e-5 * scale)


@pytest.mark.parametrize("kind", ["contouring", "contouring_diagonal"])
def test_the_contouring_correction_along_the_path_is_its_linearization(kind):
    """On a moving reference (the path's normal in the correction), the contouring controller
    less its base is the linearization's extra ``G_p``, ``G_v`` on the errors within 1e-6."""
    controller, settings = _built(kind, [])
    base, base_settings = _built("adaptive", [])
    model = controller.model
    rate = np.array([0.3, -0.2, 0.5])  # m/s, m/s, rad/s: a path speed above v_min
    reference = np.concatenate((POSE, rate, np.zeros(3)))
    (point,) = operating_points(
        model, model, reference[None], controller.control_period, controller.params.theta_nominal
    )
    own, plain = linearize(kind, settings, point), linearize("adaptive", base_settings, point)
    extra = own.position - plain.position
    assert np.any(extra != np.diag(np.diag(extra))) == (kind == "contouring")
    q_d = model.inverse_kinematics(POSE)
    q_d_dot = model.jacobian(POSE) @ rate
    rng = np.random.default_rng(6)
    states = controller.initial_state(POSE), base.initial_state(POSE)
    for _ in range(10):
        e, e_dot = rng.normal(size=3) * 1e-8, rng.normal(size=3) * 1e-6
        forces = [
            made.step(state, reference, q_d + e, q_d_dot + e_dot).force.copy()
            for made, state in zip((controller, base), states, strict=True)
        ]
        expected = -(own.position - plain.position) @ e - (own.velocity - plain.velocity) @ e_dot
        np.testing.assert_allclose(forces[0] - forces[1], expected, rtol=1e-6, atol=0)


def _random_settings(kind, settings, rng):
    """``settings`` with the tuned gains drawn log-uniformly from the kind's search range."""
    space = SEARCH_SPACES.get(kind, {})
    drawn = {name: math.exp(rng.uniform(*np.log(bounds))) for name, bounds in space.items()}
    return {**settings, **drawn}


def _decoupled(point, feedback):
    """Whether the loop splits into one-mode loops: no law states, and ``H^-1 K_p`` and
    ``H^-1 K_v`` commute (each mode is then a scalar second-order loop, whose sampled limit
    is a pole at ``z = -1`` or none)."""
    if feedback.states.count:
        return False
    force = feedback.force_matrix(point.model_inertia)
    position = np.linalg.solve(point.inertia, force[:, :3])
    velocity = np.linalg.solve(point.inertia, force[:, 3:6])
    commutator = position @ velocity - velocity @ position
    return np.linalg.norm(commutator) <= 1e-9 * np.linalg.norm(position) * np.linalg.norm(velocity)


@pytest.mark.parametrize(("kind", "overrides"), CASES)
def test_the_limit_scale_is_the_upper_end_of_every_laws_stable_scales(robot, kind, overrides):
    """Random gains from the law's search range at poses of the paper's move: where a scale
    down to a ten-thousandth of it is stable, the loop is stable just below the limit scale,
    unstable just above it and on a grid from there to the Nyquist scale. It is the Nyquist
    scale wherever the loop splits into one-mode loops (:func:`_decoupled`; every law without
    states at gains whose position and velocity parts commute through ``H^-1``), and mostly
    for the rest: a complex pair can leave first (a lagged state, or contouring's partner,
    whose per-leg position and velocity gains differ leg by leg). Where no scale is stable (a
    slow limit at every scale) it is the Nyquist scale."""
    _, settings = _built(kind, overrides)
    references = reference_samples(tr.paper(), sample_times(0.03, 1000.0))
    points = operating_points(robot, robot, references[::6], 1e-4)
    rng = np.random.default_rng(7)
    counts = {"nyquist": 0, "other": 0, "slow": 0, "none": 0, "other_decoupled": 0}
    for draw in range(200):
        point = points[draw % len(points)]
        feedback = linearize(kind, _random_settings(kind, settings, rng), point)
        scale, nyquist = limit_scale(point, feedback), nyquist_ratio(point, feedback)
        assert limit_ratio(point, feedback) == pytest.approx(1.0 / scale, rel=1e-15)
        if math.isinf(scale):
            assert nyquist == 0.0
            counts["none"] += 1
            continue
        if not any(is_stable(point, feedback, s) for s in np.geomspace(1e-4, 1, 41) * scale):
            assert scale == pytest.approx(1.0 / nyquist, rel=1e-12)
            counts["slow"] += 1
            continue
        assert is_stable(point, feedback, scale * (1 - 1e-6))
        top = 1 / (nyquist * scale) if nyquist else 1e3  # to the Nyquist scale, or far
        above = np.geomspace(1 + 1e-6, max(1 + 2e-6, top), 30) * scale
        assert not any(is_stable(point, feedback, s) for s in above)
        if scale == pytest.approx(1.0 / nyquist, rel=1e-12):
            counts["nyquist"] += 1
        else:
            counts["other"] += 1
            counts["other_decoupled"] += _decoupled(point, feedback)
    assert counts["nyquist"] >= 40, counts
    assert counts["other_decoupled"] == 0, counts  # one-mode loops leave at z = -1
    if settings.get("variant") == "lyapunov":
        # Past its second limit, Gamma K_C G_p T / 2 > K_r + m Lambda (the Nyquist matrix's
        # sign changes), it is unstable at every scale: no upper end.
        assert counts["none"] > 0, counts


def _gain_at(ratio, make_settings, points, worst):
    """The gain whose Nyquist ratio is ``ratio`` at the worst of ``points`` (``worst``) or at
    the least bad one."""
    pick = max if worst else min

    def excess(log_gain):
        settings = make_settings(math.exp(log_gain))
        return pick(limit_ratio(p, linearize(*settings, p)) for p in points) - ratio

    return math.exp(brentq(excess, math.log(1e-3), math.log(1e9), xtol=1e-12))


NO_ADAPTATION = EstimatorSettings(mode="none")
PAPER = {"K_r": 18.0, "K_e": 50.4, "Gamma": 1.03, "Lambda": 0.04, "K_C": 1.0}
LAWS = {
    # name: (the settings of a gain value, the controller of a gain value)
    "pd K_d": (
        lambda g: ("pd", {"K_p": 2e5, "K_d": g}),
        lambda robot, rate, g: pd_controller(robot, rate, K_d=g),
    ),
    "lyapunov K_r": (
        lambda g: ("as", {**PAPER, "K_r": g, "variant": "lyapunov", "accel_estimate": "desired"}),
        lambda robot, rate, g: as_controller(
            robot, rate, K_r=g, variant="lyapunov", estimator=NO_ADAPTATION
        ),
    ),
    "filtered difference Gamma": (
        lambda g: (
            "as",
            {
                **PAPER,
                "Gamma": g,
                "variant": "printed",
                "accel_estimate": "filtered_difference",
                "accel_filter_rate": 1e4,
            },
        ),
        lambda robot, rate, g: as_controller(
            robot, rate, Gamma=g, accel_estimate="filtered_difference", estimator=NO_ADAPTATION
        ),
    ),  # fmt: skip
    "per-leg K_e": (
        lambda g: (
            "as",
            {
                **PAPER,
                "K_e": [g, 0.2 * g, 0.5 * g],
                "variant": "printed",
                "accel_estimate": "desired",
            },
        ),
        lambda robot, rate, g: as_controller(
            robot, rate, K_e=[g, 0.2 * g, 0.5 * g], estimator=NO_ADAPTATION
        ),
    ),  # fmt: skip
}


@pytest.mark.parametrize("law", sorted(LAWS))
@pytest.mark.parametrize("ratio", [0.95, 1.05])
def test_the_numerical_limit_on_both_sides_by_simulation(robot, law, ratio):
    """5 % inside the numerical limit at every pose of the paper's move the run completes
    with a sub-millimetre error; 5 % outside it at every pose, it diverges (10 kHz, exact
    velocity, no adaptation)."""
    rate = 10_000.0
    make_settings, make_controller = LAWS[law]
    references = reference_samples(tr.paper(), sample_times(0.13, rate))
    points = operating_points(robot, robot, references[::25], 1.0 / rate)
    gain = _gain_at(ratio, make_settings, points, worst=ratio < 1)
    result = simulate(
        robot, make_controller(robot, rate, gain), tr.paper(), SimSettings(rate, settle_time=0.1)
    )
    if ratio < 1:
        assert result.status == "completed", result.reason
        assert np.max(np.abs(result.pose_error[:, :2])) < 1e-3
    else:
        assert result.status == "diverged", result.status


def test_a_law_without_a_linearization_is_refused_by_name():
    point = OperatingPoint(1e-4, POSE, np.zeros(3), np.eye(3), np.eye(3), np.eye(3))
    with pytest.raises(ValueError, match=r"controller = 'mine' has no linearized feedback"):
        linearize("mine", {}, point)
    with pytest.raises(ValueError, match=r"lack \['K_d'\]"):
        linearize("pd", {"K_p": 1.0}, point)
    with pytest.raises(ValueError, match=r"variant = 'other' is not allowed"):
        linearize("as", {**PAPER, "variant": "other", "accel_estimate": "desired"}, point)
