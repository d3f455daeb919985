import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, as_controller, pd_controller
from prr_experiments.robot import PRRRobot, RobotGeometry
from prr_experiments.sim import (
    PayloadSettings,
    SensorSettings,
    SimSettings,
    reference_samples,
    sample_times,
    simulate,
)


def _exact_as(robot, rate):
    return as_controller(robot, control_rate=rate, estimator=EstimatorSettings(mode="none"))


def test_pose_error_scales_with_the_control_period(robot):
    """With exact parameters the error is the zero-order-hold delay's: halving the period
    halves it (SPEC 6)."""
    peaks = []
    for rate in (5_000.0, 10_000.0, 20_000.0, 40_000.0):
        result = simulate(robot, _exact_as(robot, rate), tr.paper(), SimSettings(control_rate=rate))
        assert result.ok
        peaks.append(np.max(np.abs(result.pose_error), axis=0))
    ratios = np.array(peaks[:-1]) / np.array(peaks[1:])
    assert np.all((ratios > 1.6) & (ratios < 2.4)), ratios


def test_rk4_converges_to_the_adaptive_reference(robot):
    rate = 10_000.0
    reference = simulate(
        robot,
        _exact_as(robot, rate),
        tr.paper(),
        SimSettings(control_rate=rate, integrator="scipy"),
    )
    assert reference.ok and reference.metadata["integrator"] == "scipy"
    differences = []
    for substeps in (1, 2, 4):
        result = simulate(
            robot,
            _exact_as(robot, rate),
            tr.paper(),
            SimSettings(control_rate=rate, substeps=substeps),
        )
        differences.append(np.max(np.abs(result.pose - reference.pose)))
    # Fourth order: each halving of the step divides the difference by about 16.
    assert differences[0] / differences[1] > 10
    assert differences[1] / differences[2] > 10
    assert differences[2] < 1e-9


def test_same_config_twice_gives_identical_arrays(robot):
    settings = SimSettings(sensor=SensorSettings(position_noise=2e-6, velocity_noise=1e-4, seed=7))
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    runs = [
        simulate(
            robot,
            as_controller(robot, references=references),
            tr.paper(),
            settings,
            PayloadSettings(mass=1.0),
        )
        for _ in range(2)
    ]
    for left, right in zip(
        runs[0].to_dataframe().items(), runs[1].to_dataframe().items(), strict=True
    ):
        assert left[0] == right[0]
        np.testing.assert_array_equal(left[1].to_numpy(), right[1].to_numpy())
    other_seed = SimSettings(
        sensor=SensorSettings(position_noise=2e-6, velocity_noise=1e-4, seed=8)
    )
    third = simulate(robot, as_controller(robot, references=references), tr.paper(), other_seed)
    assert not np.array_equal(third.torque, runs[0].torque)


@pytest.mark.slow
def test_composite_estimator_converges_faster_than_gradient(robot):
    """Multi-sine, +1 kg payload, 10 kHz: the composite law brings m_P within 5 % within 10 s;
    the gradient-only law (prediction term off, P fixed at P(0)) does not.

    Gains: A-S paper gains; estimator defaults (lambda_f = 100/s, lambda_0 = 0.5/s,
    adaptation_rate = 20/s so P_kk(0) = 20 / rms_k^2, k_0 = 10 ||P(0)||), estimating
    m_P, I_P and the slider effective mass.
    """
    trajectory = tr.MultiSine(duration_s=10.0)
    references = reference_samples(trajectory, sample_times(10.0, 1_000.0))
    settings = SimSettings(settle_time=0.0)
    payload = PayloadSettings(mass=1.0)
    true_mass = robot.parameters.platform_mass + 1.0

    def time_within(result, tolerance=0.05):
        outside = np.flatnonzero(np.abs(result.theta_hat[:, 0] / true_mass - 1) > tolerance)
        if outside.size == 0:
            return 0.0
        if outside[-1] + 1 == result.time.size:
            return np.inf
        return result.time[outside[-1] + 1]

    times = {}
    for mode in ("composite", "gradient"):
        controller = as_controller(
            robot, estimator=EstimatorSettings(mode=mode), references=references
        )
        result = simulate(robot, controller, trajectory, settings, payload)
        assert result.ok
        times[mode] = time_within(result)
    assert times["composite"] < 10.0
    assert times["composite"] < times["gradient"]


def test_payload_step_changes_the_plant_at_its_time(robot):
    trajectory = tr.paper()
    base = simulate(robot, pd_controller(robot), trajectory)
    stepped = simulate(
        robot, pd_controller(robot), trajectory, payload=PayloadSettings(mass=2.0, step_time=0.01)
    )
    before = base.time <= 0.01
    np.testing.assert_array_equal(stepped.pose[before], base.pose[before])
    assert np.max(np.abs(stepped.pose[~before] - base.pose[~before])) > 1e-6
    # The truth the result records: unloaded before the step's sample, 2 kg heavier from it.
    unloaded = stepped.time < 0.01 - 1e-12
    series = stepped.theta_true_series
    assert series.shape == stepped.theta_hat.shape and 0 < unloaded.sum() < len(series)
    np.testing.assert_array_equal(
        series[unloaded], np.broadcast_to(robot.theta, series[unloaded].shape)
    )
    np.testing.assert_array_equal(
        series[~unloaded], np.broadcast_to(stepped.theta_true, series[~unloaded].shape)
    )
    assert stepped.theta_true[0] == pytest.approx(robot.theta[0] + 2.0)
    np.testing.assert_array_equal(
        base.theta_true_series, np.broadcast_to(robot.theta, series.shape)
    )


def test_torque_saturation_is_respected(robot):
    result = simulate(robot, pd_controller(robot), tr.paper(), SimSettings(torque_limit=5.0))
    assert np.max(np.abs(result.torque)) == pytest.approx(5.0)


def test_encoder_quantization(robot):
    settings = SimSettings(sensor=SensorSettings(encoder_counts=1000))
    result = simulate(robot, pd_controller(robot), tr.paper(), settings)
    resolution = robot.parameters.screw_lead / 1000
    counts = result.q_measured / resolution
    np.testing.assert_allclose(counts, np.round(counts), atol=1e-6)
    assert np.max(np.abs(result.q_measured - result.q)) <= resolution / 2 + 1e-15


def _stroke_limited(robot, margin):
    q = np.array(
        [robot.inverse_kinematics(p) for p in tr.paper().evaluate(np.linspace(0, 0.03, 301))[0]]
    )
    g = robot.geometry
    limits = np.c_[q.min(0) - margin, q.max(0) + margin]
    return PRRRobot(
        RobotGeometry(
            g.guide_points,
            g.guide_directions,
            g.platform_joints,
            g.link_length,
            stroke_limits=limits,
        )
    )


def _overshooting_pd(robot):
    return pd_controller(robot, K_p=2e6, K_d=1.0, feedforward=False)


@pytest.mark.parametrize(
    ("case", "status", "reason"),
    [
        (
            "diverged",
            "diverged",
            r"diverged at t = 0.0021 s: the platform speed exceeds sim.divergence_speed",
        ),
        ("stroke", "left_workspace", r"left_workspace at t = [0-9.]+ s: slider \d left its stroke"),
        (
            "guide",
            "singular",
            r"singular at t = [0-9.]+ s: link \d is nearly perpendicular to its guide",
        ),
        (
            "platform",
            "singular",
            r"singular at t = [0-9.]+ s: the platform is at a type ii singularity",
        ),
        (
            "fk",
            "fk_failed",
            r"fk_failed at t = 0 s: the controller's forward kinematics did not converge",
        ),
    ],
)
def test_failures_are_run_statuses_with_reasons(robot, case, status, reason):
    trajectory = tr.paper()
    settings = SimSettings()
    if case == "diverged":
        plant, controller = robot, pd_controller(robot)
        settings = SimSettings(divergence_speed=0.5)
    elif case == "stroke":
        plant = _stroke_limited(robot, 1e-4)
        controller = _overshooting_pd(plant)
    elif case == "guide":
        plant = PRRRobot(guide_singularity_threshold=0.9095)  # the move's minimum is 0.9101
        controller = _overshooting_pd(plant)
    elif case == "platform":
        plant = PRRRobot(platform_singularity_threshold=0.915)  # the move's minimum is 0.9154
        controller = _overshooting_pd(plant)
    else:
        # A controller whose model has the wrong link length (a calibration error).
        g = robot.geometry
        wrong = PRRRobot(RobotGeometry(g.guide_points, g.guide_directions, g.platform_joints, 0.25))
        plant, controller = robot, pd_controller(wrong)
    result = simulate(plant, controller, trajectory, settings)
    assert result.status == status
    assert result.reason.startswith(status)
    assert pytest.importorskip("re").match(reason, result.reason), result.reason
    # The partial run is kept: every signal up to the failure.
    assert result.time.size == result.torque.shape[0] == result.pose.shape[0]
    assert result.time.size < sample_times(0.03, 10_000.0).size


def test_bad_reference_fails_before_simulating(robot):
    with pytest.raises(tr.TrajectoryError, match=r"not usable at t = [0-9.]+ s, pose \(x="):
        simulate(robot, pd_controller(robot), tr.PointToPoint(end=(0.2, 0.0, 0.0)))


def test_controller_rate_must_match(robot):
    with pytest.raises(ValueError, match="does not match sim.control_rate = 5000 Hz"):
        simulate(robot, pd_controller(robot), tr.paper(), SimSettings(control_rate=5000.0))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        (
            {"control_rate": 0.0},
            r"sim.control_rate = 0.0 is not allowed: a number in \(10, 1e\+06\] \(Hz\)",
        ),
        ({"substeps": 0}, "sim.substeps = 0 is not allowed"),
        ({"integrator": "euler"}, "sim.integrator = 'euler' is not allowed"),
        ({"duration": -1.0}, "sim.duration = -1.0 is not allowed"),
    ],
)
def test_bad_sim_settings(kwargs, message):
    with pytest.raises(ValueError, match=message):
        SimSettings(**kwargs)
