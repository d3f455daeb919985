"""The numerical sampled-data limit of any linear feedback law (SPEC 15 "Stability"): the
one-period map against the matrix exponential, the analytic one-leg limits, a brute-force
run of the coupled recurrence, and each law's linearization against its compiled step."""

import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.optimize import brentq

from prr_experiments.control.linear_feedback import (
    LawStates,
    OperatingPoint,
    error_integral,
    linear_feedback,
    linearize,
)
from prr_experiments.control.sampled_limit import gamma_limit, velocity_gain, zoh_ratios
from prr_experiments.control.sampled_stability import (
    critical_gain,
    feedback_loop,
    is_stable,
    limit_scale,
    nyquist_ratio,
    one_period_map,
    plant_step,
    spectral_radius,
)

PERIOD, MASS = 1e-4, 22.5
AS = {
    "K_r": 18.0,
    "K_e": 50.4,
    "Gamma": 1.03,
    "Lambda": 0.04,
    "K_C": 1.0,
    "variant": "printed",
    "accel_estimate": "desired",
    "accel_filter_rate": 1e4,
}
PD = {"K_p": 2e5, "K_d": 2e3}


def one_leg_point(period=PERIOD, mass=MASS) -> OperatingPoint:
    """Decoupled legs of equal mass: the analytic limit's setting."""
    inertia = mass * np.eye(3)
    return OperatingPoint(period, np.zeros(3), np.zeros(3), np.eye(3), inertia, inertia)


def coupled_point(rng, period=PERIOD) -> OperatingPoint:
    """A coupled inertia like the robot's (sliders plus a platform part) and a model of it
    that is a little off."""
    links = rng.normal(size=(3, 3))
    inertia = MASS * np.eye(3) + links @ links.T
    model = inertia + 0.05 * np.diag(rng.uniform(size=3))
    return OperatingPoint(period, np.zeros(3), np.zeros(3), np.eye(3), inertia, model)


def test_the_plant_step_is_the_matrix_exponential_of_the_held_double_integrator():
    rng = np.random.default_rng(0)
    for _ in range(20):
        inertia = coupled_point(rng).inertia
        period = 10 ** rng.uniform(-5, -2)
        continuous = np.zeros((9, 9))
        continuous[:3, 3:6] = np.eye(3)
        continuous[3:6, 6:] = np.linalg.inv(inertia)  # the held force is the last three states
        exact = expm(continuous * period)
        transition, hold = plant_step(inertia, period)
        np.testing.assert_allclose(transition, exact[:6, :6], rtol=0, atol=1e-13)
        np.testing.assert_allclose(hold, exact[:6, 6:], rtol=1e-10, atol=0)


def test_on_one_leg_the_radius_is_below_one_exactly_where_the_analytic_conditions_hold():
    rng = np.random.default_rng(2)
    point = one_leg_point()
    checked = 0
    for _ in range(2000):
        velocity, position = 10 ** rng.uniform(0, 6), 10 ** rng.uniform(0, 9)
        lam = 10 ** rng.uniform(-2, 4)
        ratios = zoh_ratios(velocity, position, lam, PERIOD, MASS)
        feedback = linear_feedback(
            position * np.eye(3), velocity * np.eye(3), model_velocity=lam * np.eye(3)
        )
        assert nyquist_ratio(point, feedback) == pytest.approx(ratios[0], rel=1e-12)
        if min(abs(r - 1) for r in ratios) < 1e-6:
            continue  # on the boundary itself: rounding decides
        assert (spectral_radius(point, feedback) < 1) == (max(ratios) < 1), ratios
        checked += 1
    assert checked > 1900


def _position_gain(settings):
    return settings["K_r"] * settings["Lambda"] + settings["K_e"]


@pytest.mark.parametrize("K_C", [0.5, 1.0, 2.0])
def test_the_critical_gamma_by_bisection_on_the_radius_is_the_analytic_gamma_limit(K_C):
    settings = {**AS, "K_e": 5e4, "K_C": K_C}
    expected = gamma_limit(18.0, 5e4, 0.04, K_C, PERIOD, MASS)
    found = critical_gain("as", settings, "Gamma", 1e-3, 100.0, [one_leg_point()])
    assert found == pytest.approx(expected, rel=1e-6)


def _velocity_ratio(kind, settings):
    gamma = settings.get("Gamma", 0.0) if kind != "pd" else 0.0
    if kind == "pd":
        return zoh_ratios(settings["K_d"], settings["K_p"], 0.0, PERIOD, MASS)
    gains = [settings[k] for k in ("K_r", "K_e")] + [gamma, settings["Lambda"], settings["K_C"]]
    damping = velocity_gain(*gains)
    return zoh_ratios(damping, _position_gain(settings), settings["Lambda"], PERIOD, MASS)


@pytest.mark.parametrize(
    ("kind", "settings", "gain", "which"),
    [
        # Plain adaptive: K_r where the velocity ratio is 1, K_e where the position one is.
        ("adaptive", {"K_e": 50.4, "Lambda": 0.04, "K_C": 1.0}, "K_r", 0),
        ("adaptive", {"K_r": 18.0, "Lambda": 0.04, "K_C": 1.0}, "K_e", 1),
        ("as", {**AS, "K_r": 1e3}, "K_e", 0),
        ("pd", {"K_p": 2e5}, "K_d", 0),
        ("pd", {"K_d": 2e3}, "K_p", 1),
    ],
)
def test_each_critical_gain_is_a_ratio_one_boundary_of_the_analytic_limit(
    kind, settings, gain, which
):
    """Bisection on the spectral radius stops where one of ``zoh_ratios`` is 1 (the bracket
    starts inside both limits: PD's K_d above K_p T / 2)."""
    found = critical_gain(kind, settings, gain, 100.0, 1e12, [one_leg_point()])
    ratios = _velocity_ratio(kind, {**settings, gain: found})
    assert ratios[which] == pytest.approx(1.0, rel=1e-6)
    assert ratios[1 - which] < 1


def _lagged_law(rng, point):
    """A linear law with per-leg gains, a low-passed velocity in its force and an integral of
    the error: the kind of law whose first instability need not be at ``z = -1``."""
    velocity = np.diag(10 ** rng.uniform(2, 5, size=3))
    position = np.diag(10 ** rng.uniform(0, 4, size=3))
    alpha = math.exp(-(10 ** rng.uniform(3, 5)) * point.period)
    integral = error_integral(point.period, np.diag(10 ** rng.uniform(-2, 1, size=3)))
    eye, zero = np.eye(3), np.zeros((3, 3))
    states = LawStates(
        np.block([[alpha * eye, zero], [zero, integral.transition]]),
        np.vstack((zero, integral.from_error)),
        np.vstack(((1 - alpha) * eye, integral.from_rate)),
        np.hstack((np.diag(10 ** rng.uniform(1, 4, size=3)), integral.force_gain)),
        np.zeros((3, 6)),
    )
    return linear_feedback(position, velocity, model_velocity=0.1 * eye, states=states)


def test_the_nyquist_ratio_is_the_scale_where_a_pole_reaches_minus_one():
    rng = np.random.default_rng(5)
    lagged_first = 0
    for _ in range(100):
        point = coupled_point(rng)
        feedback = _lagged_law(rng, point)
        limit = 1.0 / nyquist_ratio(point, feedback)
        poles = np.linalg.eigvals(one_period_map(point, feedback, limit))
        assert np.min(np.abs(poles + 1.0)) < 1e-7
        lagged_first += spectral_radius(point, feedback, 0.99 * limit) > 1
    # A low-pass in the velocity feedback can make a complex pair leave first.
    assert lagged_first > 0


def test_the_limit_scale_is_where_the_first_pole_leaves_also_when_it_is_not_at_minus_one():
    """On the lagged laws: the loop is stable on a grid up to just below the limit scale and
    unstable just above it, where a pole is on the unit circle; below the Nyquist scale where
    a complex pair leaves first."""
    rng = np.random.default_rng(5)
    earlier = 0
    for _ in range(100):
        point = coupled_point(rng)
        feedback = _lagged_law(rng, point)
        scale, nyquist = limit_scale(point, feedback), 1.0 / nyquist_ratio(point, feedback)
        assert scale <= nyquist * (1 + 1e-12)
        radii = [spectral_radius(point, feedback, s) for s in np.linspace(0.01, 1, 100) * scale]
        if max(radii[:-1]) > 1:
            continue  # a slow limit below the grid's low end
        assert is_stable(point, feedback, scale * (1 - 1e-6))
        assert not is_stable(point, feedback, scale * (1 + 1e-6))
        poles = np.linalg.eigvals(one_period_map(point, feedback, scale))
        assert np.max(np.abs(poles)) == pytest.approx(1.0, abs=1e-7)
        earlier += scale < 0.99 * nyquist
    assert earlier > 0


def _without_ones(values, count):
    """``values`` without the ``count`` closest to 1."""
    order = np.argsort(np.abs(values - 1.0))
    return np.sort_complex(values[order[count:]])


def test_the_modes_no_feedback_moves_are_left_out_and_only_they():
    """The Lyapunov variant's ``e* = 0`` set (its force does not see it: three eigenvalues 1)
    and the common mode of an integral of ``L e`` (its force cannot reach it: one): the loop
    without them has every other eigenvalue of the whole one-period map; a PD law has none."""
    rng = np.random.default_rng(3)
    point = coupled_point(rng)
    lyapunov = linearize("as", {**AS, "variant": "lyapunov", "K_e": 5e4}, point)
    laplacian = 3 * np.eye(3) - np.ones((3, 3))
    integral = LawStates(np.eye(3), PERIOD * laplacian, np.zeros((3, 3)), 1e3 * np.eye(3),
                         np.zeros((3, 3)))  # fmt: skip
    coupled = linear_feedback(5e4 * np.eye(3), 1e3 * np.eye(3), states=integral)
    pd = linearize("pd", PD, point)
    for feedback, ones in ((lyapunov, 3), (coupled, 1), (pd, 0)):
        whole = np.linalg.eigvals(one_period_map(point, feedback))
        loop = feedback_loop(point, feedback)
        assert loop.open_loop.shape[0] == whole.size - ones
        kept = np.linalg.eigvals(loop.open_loop - loop.hold @ loop.force)
        np.testing.assert_allclose(np.sort_complex(kept), _without_ones(whole, ones), atol=1e-9)
        assert spectral_radius(point, feedback) == pytest.approx(np.max(np.abs(kept)), abs=1e-15)


def _brute_force_growth(point, settings, samples=6000, substeps=4):
    """Run the sampled loop of the printed A-S law with per-leg gains sample by sample: the
    law's force from its own equations, the plant ``H e_ddot = F`` integrated with RK4 over
    each held period. Returns the growth per sample over the last tenth (the dominant
    pole's modulus, by power iteration)."""
    K_r, K_e, gamma, lam, sync = (
        np.asarray(settings[key], dtype=float) for key in ("K_r", "K_e", "Gamma", "Lambda", "K_C")
    )
    inverse = np.linalg.inv(point.inertia)
    rng = np.random.default_rng(1)
    error, rate = rng.normal(size=3) * 1e-6, rng.normal(size=3) * 1e-4
    norms = []
    step = point.period / substeps
    for _ in range(samples):
        coupled = error + gamma * sync * rate  # e* = e + Gamma eps, eps = K_C e_dot at rest
        sliding = (1 + gamma) * rate + lam * coupled  # r
        force = -K_r * sliding - K_e * coupled - point.model_inertia @ (lam * rate)
        accel = inverse @ force
        for _ in range(substeps):  # RK4 of (e, e_dot)' = (e_dot, H^-1 F): exact for it
            k1 = (rate, accel)
            k2 = (rate + 0.5 * step * k1[1], accel)
            k3 = (rate + 0.5 * step * k2[1], accel)
            k4 = (rate + step * k3[1], accel)
            error = error + step / 6 * (k1[0] + 2 * k2[0] + 2 * k3[0] + k4[0])
            rate = rate + step * accel
        norms.append(math.hypot(*(error / PERIOD), *rate))
    tail = samples // 10
    return (norms[-1] / norms[-1 - tail]) ** (1.0 / tail)


@pytest.mark.parametrize("fraction", [0.99, 1.01])
def test_the_coupled_loop_grows_exactly_when_its_radius_is_above_one(robot, fraction):
    """Three legs with different K_e on the robot's inertia at the paper's start pose, at 1 %
    inside and outside the numerical limit: the radius predicts a brute-force run of the
    loop, and the one-leg limit on the lightest mode (which calls both unstable) does not."""
    pose = np.array([0.0, 0.0, math.radians(10)])
    q = robot.inverse_kinematics(pose)
    inertia = robot.joint_inertia(q, guess=pose)
    point = OperatingPoint(PERIOD, pose, np.zeros(3), robot.jacobian(pose), inertia, inertia)
    legs = np.array([1.0, 0.2, 0.2])

    def excess(log_scale):
        settings = {**AS, "K_e": list(math.exp(log_scale) * legs)}
        return nyquist_ratio(point, linearize("as", settings, point)) - fraction

    K_e = math.exp(brentq(excess, 0.0, math.log(1e9), xtol=1e-14)) * legs
    settings = {**AS, "K_e": list(K_e)}
    radius = spectral_radius(point, linearize("as", settings, point))
    growth = _brute_force_growth(point, settings)
    assert growth == pytest.approx(radius, abs=1e-5)
    assert (growth > 1) == (radius > 1) == (fraction > 1)
    lightest = np.linalg.eigvalsh(inertia)[0]
    one_leg = zoh_ratios(velocity_gain(18.0, K_e[0], 1.03, 0.04, 1.0), 0, 0.04, PERIOD, lightest)
    assert one_leg[0] > 1.01  # the decoupled estimate: unstable, also for the stable gains
