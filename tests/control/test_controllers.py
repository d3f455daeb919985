import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import (
    EstimatorSettings,
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
    estimation,
    matched_adaptive_gains,
    pd_controller,
)
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import (
    PayloadSettings,
    SensorSettings,
    SimSettings,
    reference_samples,
    sample_times,
    simulate,
)

PAPER_REFERENCES = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))


def _fields(result):
    return {
        name: getattr(result, name)
        for name in (
            "pose",
            "torque",
            "theta_hat",
            "gain_diagonal",
            "tracking_error",
            "sliding_variable",
        )
    }


def test_as_with_zero_gamma_is_plain_adaptive_exactly(robot: PRRRobot):
    payload = PayloadSettings(mass=0.5)
    runs = []
    for controller in (
        as_controller(robot, Gamma=0.0, references=PAPER_REFERENCES),
        adaptive_controller(robot, references=PAPER_REFERENCES),
    ):
        runs.append(simulate(robot, controller, tr.paper(), payload=payload))
    assert runs[0].status == runs[1].status == "completed"
    for name, value in _fields(runs[0]).items():
        np.testing.assert_array_equal(value, getattr(runs[1], name), err_msg=name)
    # ... and the synchronization term does change the A-S run.
    synchronized = simulate(
        robot, as_controller(robot, references=PAPER_REFERENCES), tr.paper(), payload=payload
    )
    assert not np.array_equal(synchronized.torque, runs[1].torque)


@pytest.mark.parametrize("kind", ["as", "adaptive", "pd"])
def test_controller_replayed_on_recorded_measurements_gives_the_same_torques(robot, kind):
    """The controller uses nothing but the reference and the measurements."""

    def build():
        if kind == "pd":
            return pd_controller(robot)
        make = as_controller if kind == "as" else adaptive_controller
        return make(robot, references=PAPER_REFERENCES)

    settings = SimSettings(
        sensor=SensorSettings(
            position_noise=1e-6, encoder_counts=4096, velocity="difference", seed=3
        )
    )
    result = simulate(robot, build(), tr.paper(), settings, PayloadSettings(mass=1.0))
    assert result.ok
    replay = build()
    state = replay.initial_state(result.pose_desired[0])
    references = np.hstack(
        [result.pose_desired, result.pose_rate_desired, tr.paper().evaluate(result.time)[2]]
    )
    torques = np.array(
        [
            replay.step(state, reference, q, q_dot).torque
            for reference, q, q_dot in zip(
                references, result.q_measured, result.q_dot_measured, strict=True
            )
        ]
    )
    np.testing.assert_array_equal(torques, result.torque)


@pytest.mark.parametrize("kind", ["as", "pd"])
def test_runs_leave_the_controller_unchanged(robot, kind):
    """Two runs of one controller object, in either order, equal runs of fresh objects: a run
    never writes into the controller (oracle parameters, torque limit, state)."""

    def build():
        if kind == "pd":
            return pd_controller(robot)
        return as_controller(
            robot,
            estimator=EstimatorSettings(mode="oracle"),
            references=PAPER_REFERENCES,
            true_theta=robot.theta,
        )

    limited = (SimSettings(torque_limit=5.0), PayloadSettings(mass=1.0))
    free = (SimSettings(), PayloadSettings())
    fresh = {
        name: simulate(robot, build(), tr.paper(), *case)
        for name, case in (("limited", limited), ("free", free))
    }
    assert np.max(np.abs(fresh["limited"].torque)) == pytest.approx(5.0)
    assert np.max(np.abs(fresh["free"].torque)) > 20.0
    for order in (("limited", "free"), ("free", "limited")):
        shared = build()
        for name in order:
            case = limited if name == "limited" else free
            result = simulate(robot, shared, tr.paper(), *case)
            np.testing.assert_array_equal(result.torque, fresh[name].torque, err_msg=str(order))
            np.testing.assert_array_equal(result.theta_hat, fresh[name].theta_hat)


def test_gain_matrix_update_is_the_exact_inverse_update():
    rng = np.random.default_rng(1)
    root = rng.normal(size=(6, 6))
    gain = root @ root.T + 0.1 * np.eye(6)
    prediction = rng.normal(size=(3, 6))
    forgetting, dt = 0.7, 1e-3
    updated = gain.copy()
    estimation.update_gain_matrix(
        updated, prediction, forgetting, dt, np.empty((6, 3)), np.empty((6, 6))
    )
    expected_inverse = (1 - forgetting * dt) * np.linalg.inv(gain) + dt * prediction.T @ prediction
    np.testing.assert_allclose(np.linalg.inv(updated), expected_inverse, rtol=1e-9)
    np.testing.assert_allclose(updated, updated.T, atol=0)
    assert np.linalg.eigvalsh(updated).min() > 0


def test_spectral_norm_by_power_iteration():
    rng = np.random.default_rng(2)
    root = rng.normal(size=(6, 6))
    gain = root @ root.T
    vector = np.full(6, 1 / np.sqrt(6))
    for _ in range(20):
        norm = estimation.spectral_norm(gain, vector)
    assert norm == pytest.approx(np.linalg.eigvalsh(gain).max(), rel=1e-9)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (
            lambda r: as_controller(r, K_r=-1.0, references=PAPER_REFERENCES),
            r"K_r = -1.0 is not allowed",
        ),
        (
            lambda r: as_controller(r, Lambda=0.0, references=PAPER_REFERENCES),
            r"Lambda = 0.0 is not allowed",
        ),
        (
            lambda r: as_controller(r, K_C=[1, 1, 0], references=PAPER_REFERENCES),
            r"K_C = \[1, 1, 0\] is not allowed",
        ),
        (lambda r: pd_controller(r, K_p=0.0), r"K_p = 0.0 is not allowed"),
        (lambda r: pd_controller(r, control_rate=-5.0), r"control_rate = -5.0 is not allowed"),
        (lambda r: as_controller(r), r"needs `references`"),
        (
            lambda r: as_controller(
                r, estimator=EstimatorSettings(mode="oracle"), references=PAPER_REFERENCES
            ),
            "needs the plant's true_theta",
        ),
    ],
)
def test_bad_controller_settings(robot, make, message):
    with pytest.raises(ValueError, match=message):
        make(robot)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"mode": "kalman"}, "estimator.mode = 'kalman' is not allowed"),
        ({"estimated": ("payload",)}, r"unknown \['payload'\]"),
        ({"gain_bound_ratio": 1.0}, "gain_bound_ratio = 1.0 is not allowed"),
        ({"initial_gain": [1, 1, 1, 1, 1, -1]}, "positive definite"),
        ({"filter_rate": 0.0}, "filter_rate = 0.0 is not allowed"),
        (
            {"estimated": ("viscous_friction", "viscous_1")},
            "cannot tell them apart",
        ),
    ],
)
def test_bad_estimator_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        EstimatorSettings(**kwargs)


def test_oracle_is_labelled(robot):
    controller = as_controller(
        robot,
        estimator=EstimatorSettings(mode="oracle"),
        references=PAPER_REFERENCES,
        true_theta=robot.theta,
    )
    result = simulate(robot, controller, tr.paper())
    assert result.oracle and result.estimator == "oracle"
    assert result.to_dataframe().attrs["oracle"] is True


def test_regressor_column_rms_matches_the_friendly_api(robot):
    from prr_experiments.control import regressor_column_rms

    references = reference_samples(tr.MultiSine(duration_s=0.5), sample_times(0.5, 200.0))
    squares = np.zeros(6)
    for row in references:
        pose, rate, accel = row[:3], row[3:6], row[6:]
        jac = robot.jacobian(pose)
        q_dot = jac @ rate
        q_ddot = jac @ accel + robot.jacobian_rate(pose, rate) @ rate
        q = robot.inverse_kinematics(pose)
        squares += np.sum(robot.regressor(q, q_dot, q_dot, q_ddot, guess=pose) ** 2, axis=0)
    expected = np.sqrt(squares / (3 * len(references)))
    np.testing.assert_allclose(regressor_column_rms(robot, references), expected, rtol=1e-12)


def _lyapunov_values(robot, result, K_e, coupling):
    """V = r^T H r / 2 + e*^T K e* / 2 with K = K_e (I + K_B)^-1 (exact parameters)."""
    values = []
    for q, pose, sliding, coupled in zip(
        result.q, result.pose, result.sliding_variable, result.coupled_error, strict=True
    ):
        inertia = robot.joint_inertia(q, guess=pose)
        values.append(
            0.5 * sliding @ inertia @ sliding + 0.5 * K_e / (1 + coupling) * coupled @ coupled
        )
    return np.array(values)


@pytest.mark.parametrize(
    "gains",
    [{}, {"K_r": 2000.0, "K_e": 2e5, "Lambda": 5.0}],
    ids=["paper gains", "stiff gains"],
)
def test_lyapunov_variant_never_increases_its_lyapunov_function(robot, gains):
    """Eq. 20 with the variant's r and K_e (I + K_B)^-1: non-increasing along a 0.5 s run from an
    initial error, sampled at 10 kHz (exact parameters, no adaptation)."""
    hold = tr.PointToPoint(start=tr.PAPER_START, end=tr.PAPER_START, move_time=0.01)
    controller = as_controller(
        robot, estimator=EstimatorSettings(mode="none"), variant="lyapunov", **gains
    )
    settings = SimSettings(initial_offset=(0.001, -0.0005, 0.01), duration=0.5)
    result = simulate(robot, controller, hold, settings)
    assert result.ok
    values = _lyapunov_values(robot, result, gains.get("K_e", 50.4), 1.03 * 1.0)
    assert np.all(np.diff(values) <= 1e-12 * values[0])
    assert values[-1] < 0.9 * values[0]
    if gains:
        # With e* -> 0 and a resting reference, sigma = K_C e, so the error itself vanishes.
        assert np.max(np.abs(result.pose_error[-1])) < 1e-9


def test_lyapunov_variant_with_zero_gamma_is_plain_adaptive(robot):
    runs = [
        simulate(robot, make(robot, references=PAPER_REFERENCES), tr.paper())
        for make in (
            lambda r, **k: as_controller(r, Gamma=0.0, variant="lyapunov", **k),
            adaptive_controller,
        )
    ]
    np.testing.assert_array_equal(runs[0].torque, runs[1].torque)


@pytest.mark.parametrize(
    ("filter_rate", "gamma", "stable"),
    [
        (1e6, 0.9, True),  # (almost) unfiltered: the limit is Gamma (1 + Lambda K_C) < 1
        (1e6, 1.03, False),  # ... which the paper's own Gamma breaks
        (1e4, 1.9, True),  # filtered at 10,000 rad/s, 10 kHz: limit Gamma < 2.08
        (1e4, 2.3, False),
    ],
)
def test_filtered_difference_stability_limit(robot, filter_rate, gamma, stable):
    """The algebraic loop of a differenced-velocity acceleration: with the filter pole
    a = exp(-w_f T) the loop is stable iff Gamma (1 + Lambda K_C) < (1 + a) / (1 - a)."""
    alpha = np.exp(-filter_rate / 10_000.0)
    predicted = gamma * (1 + 0.04 * 1.0) < (1 + alpha) / (1 - alpha)
    assert predicted == stable
    controller = as_controller(
        robot,
        Gamma=gamma,
        estimator=EstimatorSettings(mode="none"),
        accel_estimate="filtered_difference",
        accel_filter_rate=filter_rate,
    )
    result = simulate(robot, controller, tr.paper(), SimSettings(settle_time=0.1))
    assert (result.status == "completed") == stable, result.reason
    if stable:
        assert np.max(np.abs(result.torque)) < 30.0


def test_unexcited_parameter_gets_a_bounded_initial_gain(robot):
    """A circle at constant orientation hardly excites the platform inertia (column RMS 5e-14):
    its P(0) is bounded by the excitation floor, and velocity noise no longer throws the
    estimate off (before the floor the run left the workspace at 0.2 ms)."""
    from prr_experiments.control.excitation import (
        UNEXCITED_FRACTION,
        excitation_floor,
        regressor_column_rms,
    )
    from prr_experiments.sim import SensorSettings, SimSettings, simulate
    from prr_experiments.sim.setup import reference_samples, sample_times

    circle = tr.Circle()
    references = reference_samples(circle, sample_times(circle.duration, 2_000.0))
    rms = regressor_column_rms(robot, references)
    floored = excitation_floor(rms, robot.theta)
    share = floored * robot.theta
    assert rms[1] < 1e-10 and np.isclose(share[1], UNEXCITED_FRACTION * share.max())
    excited = rms * robot.theta >= share[1]
    np.testing.assert_array_equal(floored[excited], rms[excited])
    controller = as_controller(robot, references=references)
    noisy = SimSettings(sensor=SensorSettings(velocity_noise=1e-4))
    assert simulate(robot, controller, circle, noisy).ok


def _feedback(controller, signals):
    """The feedback part of a sample's force, ``-K_r r - K_e e*`` (N)."""
    sync = controller.params.law.gains
    return -sync.K_r * signals.sliding_variable - sync.K_e * signals.coupled_error


@pytest.mark.parametrize("moving", [False, True])
def test_matched_adaptive_has_the_e_dot_and_e_feedback_of_as(robot, moving):
    """Issue 16: with the coupling term switched off (a resting reference, or the controller's
    pose on the reference) and no adaptation, the matched plain adaptive controller's feedback
    force equals A-S's at random states, to rounding."""
    rng = np.random.default_rng(16)
    gains = dict(K_r=[18.0, 30.0, 5.0], K_e=[50.4, 2e3, 7.0], Gamma=[1.03, 0.2, 3.0])
    gains.update(Lambda=[0.04, 5.0, 120.0], K_C=[1.0, 0.5, 2.0])
    off = EstimatorSettings(mode="none")
    synchronized = as_controller(robot, estimator=off, **gains)
    matched = adaptive_matched_controller(robot, estimator=off, **gains)
    expected = matched_adaptive_gains(**gains)
    np.testing.assert_array_equal(matched.params.law.gains.K_r, expected["K_r"])
    np.testing.assert_array_equal(matched.params.law.gains.Lambda, expected["Lambda"])
    np.testing.assert_array_equal(matched.params.law.gains.Gamma, np.zeros(3))
    compared = 0
    for _ in range(50):
        pose_d = np.array([0.02, 0.01, np.deg2rad(30)]) + rng.uniform(-1, 1, 3) * [0.01, 0.01, 0.3]
        rate_d = rng.normal(size=3) * [0.3, 0.3, 10.0] if moving else np.zeros(3)
        reference = np.concatenate([pose_d, rate_d, rng.normal(size=3) * [50, 50, 2000]])
        # Moving: the controller's pose is the reference pose (J_P(X_hat) = J_P(X_d)).
        pose = pose_d if moving else pose_d + rng.normal(size=3) * [1e-3, 1e-3, 1e-2]
        q = robot.inverse_kinematics(pose)
        q_dot = robot.jacobian(pose) @ (rate_d + rng.normal(size=3) * [0.05, 0.05, 2.0])
        forces = [
            _feedback(c, c.step(c.initial_state(pose), reference, q, q_dot))
            for c in (synchronized, matched)
        ]
        np.testing.assert_allclose(
            forces[1], forces[0], rtol=1e-12, atol=1e-12 * np.max(np.abs(forces[0]))
        )
        compared += 1
    assert compared == 50
    # ... and plain adaptive at the A-S gains is not matched (the property is not trivial).
    plain = adaptive_controller(robot, estimator=off, K_r=gains["K_r"], K_e=gains["K_e"],
                                Lambda=gains["Lambda"], K_C=gains["K_C"])  # fmt: skip
    state = plain.initial_state(pose)
    assert not np.allclose(_feedback(plain, plain.step(state, reference, q, q_dot)), forces[0])


def test_matched_gains_at_the_papers_gains():
    # Issue 16's numbers: K_r' = 18 * 2.03 + (18 * 0.04 + 50.4) * 1.03 = 89.1936,
    # Lambda' = 0.72 / 89.1936.
    matched = matched_adaptive_gains(K_r=18.0, K_e=50.4, Gamma=1.03, Lambda=0.04, K_C=1.0)
    np.testing.assert_allclose(matched["K_r"], 89.1936, rtol=1e-15)
    np.testing.assert_allclose(matched["Lambda"], 0.72 / 89.1936, rtol=1e-15)
    np.testing.assert_array_equal(matched["K_e"], 50.4)
    # Gamma = 0: the matched controller is plain adaptive at the same gains.
    same = matched_adaptive_gains(K_r=18.0, K_e=50.4, Gamma=0.0, Lambda=0.04, K_C=1.0)
    np.testing.assert_allclose(same["K_r"], 18.0, rtol=1e-15)
    np.testing.assert_allclose(same["Lambda"], 0.04, rtol=1e-15)


@pytest.mark.parametrize(
    ("gains", "message"),
    [
        (
            dict(K_r=[[18.0, 1.0], [0.0, 18.0]]),
            r"K_r = \[\[18.0, 1.0\], \[0.0, 18.0\]\] is not allowed: a number or three numbers",
        ),
        (dict(Gamma=-0.1), r"Gamma = -0.1 is not allowed: each entry finite and >= 0"),
        (dict(Lambda=0.0), r"Lambda = 0.0 is not allowed: each entry finite and > 0"),
    ],
)
def test_matched_gains_refuse_full_matrices_and_bad_values(gains, message):
    # The formula holds leg by leg for diagonal gains only; a matrix is refused by name.
    values = dict(K_r=18.0, K_e=50.4, Gamma=1.03, Lambda=0.04, K_C=1.0) | gains
    with pytest.raises(ValueError, match=message):
        matched_adaptive_gains(**values)
