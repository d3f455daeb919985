"""Sun's leg cross-coupling in the adaptive law (``controller=cross_coupled``) and its diagonal
partner: the Laplacian, the reduction to plain adaptive control, the partner's split, the
Lyapunov function and the sampled-data margin of the defaults."""

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, adaptive_controller
from prr_experiments.control.gains import diagonal_part, leg_laplacian
from prr_experiments.control.laws.cross_coupled import cross_coupled_controller
from prr_experiments.control.sampled_limit import lightest_joint_mass
from prr_experiments.sim import PayloadSettings, SimSettings, simulate
from tests.control.laws.conftest import (
    PAPER_REFERENCES,
    assert_relatively_close,
    assert_same_run,
    one_period_map,
    random_sample,
)

OFF = EstimatorSettings(mode="none")
#: Different gains on each leg, so that the diagonal gains' products are checked leg by leg.
GAINS = dict(K_r=[18.0, 30.0, 5.0], K_e=[50.4, 2e3, 7.0], Lambda=[0.04, 5.0, 120.0], beta=3.0)


def test_laplacian_is_suns_synchronization_error_of_the_legs():
    laplacian = leg_laplacian()
    errors = np.random.default_rng(1).normal(size=(20, 3))
    for e in errors:
        pairwise = e - np.roll(e, -1)  # Sun's eps_i = e_i - e_{i+1}
        np.testing.assert_allclose(laplacian @ e, pairwise - np.roll(pairwise, 1), atol=1e-15)
        np.testing.assert_allclose(laplacian @ e, 2 * e - np.roll(e, -1) - np.roll(e, 1))
    np.testing.assert_array_equal(laplacian @ np.ones(3), np.zeros(3))
    np.testing.assert_array_equal(diagonal_part(laplacian), 2.0 * np.eye(3))


def test_equal_leg_errors_are_a_rotation_of_the_platform(robot):
    """What the coupling leaves alone: on this layout J_P^-1 (1, 1, 1) is a pure rotation at
    the paper move's end poses and within 1.6 mm/rad of one along it (docs)."""
    for pose in (tr.PAPER_START, tr.PAPER_END):
        direction = np.linalg.solve(robot.jacobian(np.array(pose)), np.ones(3))
        assert np.linalg.norm(direction[:2]) < 1e-12 * abs(direction[2])
    samples = PAPER_REFERENCES[:201:10]
    ratios = [
        np.linalg.norm(d[:2]) / abs(d[2])
        for d in (np.linalg.solve(robot.jacobian(ref[:3]), np.ones(3)) for ref in samples)
    ]
    assert 1e-4 < max(ratios) < 1.6e-3


@pytest.mark.parametrize("diagonal", [False, True], ids=["law", "partner"])
def test_zero_beta_is_plain_adaptive_bit_for_bit(robot, diagonal):
    payload = PayloadSettings(mass=0.5)  # so that the adaptation has something to do
    runs = [
        simulate(robot, controller, tr.paper(), payload=payload)
        for controller in (
            cross_coupled_controller(
                robot, beta=0.0, references=PAPER_REFERENCES, diagonal=diagonal
            ),
            adaptive_controller(robot, references=PAPER_REFERENCES),
        )
    ]
    assert_same_run(*runs)
    coupled = simulate(
        robot, cross_coupled_controller(robot, references=PAPER_REFERENCES), tr.paper()
    )
    assert coupled.ok and not np.array_equal(coupled.torque, runs[1].torque)


def _derived_gains(coupling):
    """The law's feedback ``-K_r r - K_e e*_L = -G_p e - G_v e_dot - G_i sigma`` as (3, 3)
    gains, ``sigma = integral(e)`` (docs/controllers.md): ``G_v = K_r``,
    ``G_p = K_r (beta C + Lambda) + K_e``, ``G_i = (K_r Lambda + K_e) beta C``, with ``C`` the
    coupling (``L``; ``2 I`` for the partner)."""
    K_r, K_e, lam = (np.diag(GAINS[name]) for name in ("K_r", "K_e", "Lambda"))
    beta = GAINS["beta"]
    return K_r @ (beta * coupling + lam) + K_e, K_r, (K_r @ lam + K_e) @ (beta * coupling)


def _random_steps(robot, controller, seed, count=50):
    """Steps of ``controller`` at ``count`` random states with a random history
    ``sigma = integral(e)`` (the memory holds ``C sigma``): ``(z, signals, memory before,
    memory after)`` each, ``z = (e, e_dot, sigma)`` (9,)."""
    rng = np.random.default_rng(seed)
    coupling = controller.params.law.coupling
    steps = []
    for _ in range(count):
        reference, pose, q, q_dot = random_sample(robot, rng)
        state = controller.initial_state(pose)
        history = rng.normal(size=3) * 1e-3
        state.law.integral[:] = coupling @ history
        before = state.law.integral.copy()
        signals = controller.step(state, reference, q, q_dot)
        rate = q_dot - signals.q_dot_desired
        z = np.concatenate([signals.tracking_error, rate, history])
        steps.append((z, signals, before, state.law.integral.copy()))
    return steps


def _feedback(controller, signals):
    """The feedback part of a sample's force, ``-K_r r - K_e e*_L`` (N)."""
    law = controller.params.law
    return -law.K_r * signals.sliding_variable - law.K_e * signals.coupled_error


def test_law_is_its_partner_plus_the_off_diagonal_part(robot):
    """At 50 random states the law's feedback force is the partner's plus the off-diagonal
    part ``-(G_p - diag G_p) e - (G_i - diag G_i) sigma`` (to 1e-12); the gains identified from
    the forces are the derived ones, and the partner's are their diagonals."""
    law = cross_coupled_controller(robot, estimator=OFF, **GAINS)
    partner = cross_coupled_controller(robot, estimator=OFF, diagonal=True, **GAINS)
    assert (law.kind, partner.kind) == ("cross_coupled", "cross_coupled_diagonal")
    position, _, integral = _derived_gains(leg_laplacian())
    identified = {}
    law_steps, partner_steps = _random_steps(robot, law, 24), _random_steps(robot, partner, 24)
    for (z, signals, *_), (same_z, partner_signals, *_) in zip(
        law_steps, partner_steps, strict=True
    ):
        np.testing.assert_array_equal(z, same_z)
        e, history = z[:3], z[6:]
        off_diagonal = (
            -(position - diagonal_part(position)) @ e
            - (integral - diagonal_part(integral)) @ history
        )
        difference = _feedback(law, signals) - _feedback(partner, partner_signals)
        assert_relatively_close(difference, off_diagonal)
    # The feedback is linear in z: the 50 states identify each controller's gains.
    for name, controller, steps in (("law", law, law_steps), ("partner", partner, partner_steps)):
        states = np.array([z for z, *_ in steps])
        forces = np.array([_feedback(controller, signals) for _, signals, *_ in steps])
        identified[name] = -np.linalg.lstsq(states, forces, rcond=None)[0].T
    for name, coupling in (("law", leg_laplacian()), ("partner", 2.0 * np.eye(3))):
        expected = np.hstack(_derived_gains(coupling))
        scale = np.abs(expected).max()
        np.testing.assert_allclose(identified[name], expected, rtol=1e-9, atol=1e-9 * scale)
    for k in range(3):  # G_p, G_v, G_i: the partner keeps each leg's own gain, and only that
        law_gain = identified["law"][:, 3 * k : 3 * k + 3]
        partner_gain = identified["partner"][:, 3 * k : 3 * k + 3]
        scale = np.abs(law_gain).max()
        np.testing.assert_allclose(np.diag(partner_gain), np.diag(law_gain), rtol=1e-9)
        np.testing.assert_allclose(partner_gain - diagonal_part(partner_gain), 0, atol=1e-9 * scale)


def test_reference_velocity_makes_r_the_coupled_errors_rate_plus_lambda(robot):
    """``e*_L = e + beta integral(L e)`` and ``r = e*_L_dot + Lambda e*_L`` exactly, with
    ``e*_L_dot = e_dot + beta L e``; the integral moves by one period of ``L e``."""
    controller = cross_coupled_controller(robot, estimator=OFF, **GAINS)
    for z, signals, before, after in _random_steps(robot, controller, 7, count=10):
        e, rate = z[:3], z[3:6]
        coupled = e + GAINS["beta"] * before
        np.testing.assert_array_equal(signals.coupled_error, coupled)
        coupled_rate = rate + GAINS["beta"] * leg_laplacian() @ e
        assert_relatively_close(signals.sliding_variable, coupled_rate + GAINS["Lambda"] * coupled)
        assert_relatively_close(after, before + 1e-4 * leg_laplacian() @ e)


def _lyapunov_values(robot, result, gains):
    """``V = r^T H r / 2 + e*_L^T K_e e*_L / 2`` along the run (exact parameters), and the
    dissipation its derivative says it loses, ``r^T (K_r + F_v) r + Lambda K_e |e*_L|^2``."""
    K_r, K_e, lam = (gains.get(name, default) for name, default in DEFAULTS.items())
    values, rates = [], []
    for q, pose, sliding, coupled in zip(
        result.q, result.pose, result.sliding_variable, result.coupled_error, strict=True
    ):
        inertia = robot.joint_inertia(q, guess=pose)
        values.append(0.5 * sliding @ inertia @ sliding + 0.5 * K_e * coupled @ coupled)
        friction = robot.parameters.viscous_friction
        rates.append((K_r + friction) * sliding @ sliding + lam * K_e * coupled @ coupled)
    return np.array(values), np.array(rates)


DEFAULTS = {"K_r": 18.0, "K_e": 50.4, "Lambda": 0.04}


@pytest.mark.parametrize("diagonal", [False, True], ids=["law", "partner"])
@pytest.mark.parametrize(
    "gains",
    [{}, {"K_r": 2000.0, "K_e": 2e5, "Lambda": 5.0, "beta": 20.0}],
    ids=["default gains", "stiff gains"],
)
def test_lyapunov_function_never_increases(robot, gains, diagonal):
    """With exact parameters and no adaptation ``H r_dot + (C + F_v + K_r) r + K_e e*_L = 0``
    and ``r = e*_L_dot + Lambda e*_L``, so ``V_dot = -r^T (K_r + F_v) r - Lambda K_e |e*_L|^2``:
    along a 0.5 s run from an initial error sampled at 10 kHz ``V`` never increases and what
    it loses is that dissipation's integral (to the sampling's 1 %: ``K_r T / m`` is 0.009
    with the stiff gains)."""
    hold = tr.PointToPoint(start=tr.PAPER_START, end=tr.PAPER_START, move_time=0.01)
    controller = cross_coupled_controller(robot, estimator=OFF, diagonal=diagonal, **gains)
    settings = SimSettings(initial_offset=(0.001, -0.0005, 0.01), duration=0.5)
    result = simulate(robot, controller, hold, settings)
    assert result.ok
    values, dissipation = _lyapunov_values(robot, result, gains)
    assert np.all(np.diff(values) <= 1e-12 * values[0])
    lost = np.concatenate([[0.0], np.cumsum(0.5 * (dissipation[1:] + dissipation[:-1]) * 1e-4)])
    assert np.max(np.abs(values[0] - values - lost)) < 1e-2 * lost[-1]
    if gains:
        # r -> 0 and e*_L -> 0 give e -> 0: then e_dot = -beta C e (the common mode of the
        # integral stays 0), at 20 / s and more here.
        assert np.max(np.abs(result.pose_error[-1])) < 1e-9


def _linear_loop(mass, beta, coupling):
    """The one-period map at 10 kHz of the law linearized at a resting reference with the
    default ``K_r, K_e, Lambda`` (exact model, ``H = mass I``; the model term ``H u_dot``
    adds ``H (beta C + Lambda)`` to the velocity gain and ``H Lambda beta C`` to the position
    gain), on ``(e, e_dot, sigma)``, ``sigma = integral(e)``."""
    K_r, K_e, lam = 18.0, 50.4, 0.04
    inertia, eye = mass * np.eye(3), np.eye(3)
    velocity = inertia @ (beta * coupling + lam * eye) + K_r * eye
    position = inertia @ (lam * beta * coupling) + K_r * (beta * coupling + lam * eye) + K_e * eye
    integral = (K_r * lam + K_e) * beta * coupling
    return one_period_map(inertia, velocity, position, 1e-4, integral)


def _loop_radius(mass, beta, coupling):
    """The spectral radius of :func:`_linear_loop` without the common mode of ``sigma``,
    which ``L`` does not feed back: an eigenvalue 1 of the law, on ``sigma`` alone."""
    values, vectors = np.linalg.eig(_linear_loop(mass, beta, coupling))
    common = np.concatenate([np.zeros(6), np.ones(3) / np.sqrt(3)])
    kept = [
        abs(value)
        for value, vector in zip(values, vectors.T, strict=True)
        if not (abs(value - 1.0) < 1e-12 and abs(abs(common @ vector) - 1.0) < 1e-9)
    ]
    if not np.allclose(coupling, 2.0 * np.eye(3)):
        assert len(kept) == 8  # exactly one such mode for L
    return max(kept)


def test_defaults_are_far_inside_the_sampled_data_limit(robot):
    """The linearized loop at a resting reference with the defaults at 10 kHz: the one-period
    map's spectral radius is below 1 for the law and its partner, and reaches 1 only at a
    ``beta`` 20,000 times the default, where the model term's velocity gain ``m beta
    lambda_max(C)`` (``lambda_max`` 3 for ``L``, 2 for ``2 I``) reaches ``2 m / T`` (docs)."""
    mass = lightest_joint_mass(robot, PAPER_REFERENCES)
    for coupling in (leg_laplacian(), 2.0 * np.eye(3)):
        assert _loop_radius(mass, 0.324, coupling) < 1.0
    assert (
        _loop_radius(mass, 6_600.0, leg_laplacian())
        < 1.0
        < _loop_radius(mass, 6_700.0, leg_laplacian())
    )
    partner = 2.0 * np.eye(3)
    assert _loop_radius(mass, 9_950.0, partner) < 1.0 < _loop_radius(mass, 10_050.0, partner)


@pytest.mark.parametrize("diagonal", [False, True], ids=["law", "partner"])
def test_paper_move_completes_at_the_defaults(robot, diagonal):
    controller = cross_coupled_controller(robot, references=PAPER_REFERENCES, diagonal=diagonal)
    result = simulate(robot, controller, tr.paper())
    assert result.status == "completed", result.reason
    assert np.max(np.abs(result.pose_error[:, :2])) < 2e-4  # the zero-order hold's 0.1 mm


@pytest.mark.parametrize(
    ("beta", "message"),
    [
        (-0.1, r"beta = -0.1 is not allowed: one finite number >= 0 \(1/s\)"),
        ([0.1, 0.2, 0.3], r"beta = \[0.1, 0.2, 0.3\] is not allowed: one finite number"),
        (float("nan"), r"beta = nan is not allowed"),
    ],
)
def test_bad_beta_is_refused(robot, beta, message):
    with pytest.raises(ValueError, match=message):
        cross_coupled_controller(robot, beta=beta, estimator=OFF)
