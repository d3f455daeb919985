import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.robot import PRRRobot

DEG = np.pi / 180
TRAJECTORIES = {
    "paper": tr.paper(),
    "paper_slow": tr.paper(speed=0.2),
    "literal": tr.paper_eq25_literal(),
    "quintic": tr.PointToPoint(profile="quintic"),
    "circle": tr.Circle(),
    "multisine": tr.MultiSine(duration_s=1.0),
}


@pytest.mark.parametrize("name", sorted(TRAJECTORIES))
def test_analytic_derivatives_match_finite_differences(name):
    trajectory = TRAJECTORIES[name]
    times = np.linspace(0.0, trajectory.duration * 1.1, 397)[1:-1]
    step = 1e-7 * trajectory.duration
    pose, rate, accel = trajectory.evaluate(times)
    ahead, behind = trajectory.evaluate(times + step), trajectory.evaluate(times - step)
    np.testing.assert_allclose(
        rate, (ahead[0] - behind[0]) / (2 * step), atol=1e-6 * np.abs(rate).max()
    )
    np.testing.assert_allclose(
        accel, (ahead[1] - behind[1]) / (2 * step), atol=1e-5 * np.abs(accel).max()
    )


def test_paper_move_50_degree_reading():
    trajectory = tr.paper()
    pose, rate, accel = trajectory.evaluate([0.0, 0.010, 0.020, 0.025])
    np.testing.assert_allclose(pose[0], [0.0, 0.0, 10 * DEG])
    np.testing.assert_allclose(pose[2], [0.020, 0.010, 60 * DEG])
    np.testing.assert_allclose(pose[3], pose[2])  # held
    np.testing.assert_allclose(rate[[0, 2, 3]], 0.0, atol=1e-12)  # rest to rest
    # Mean velocities of the paper's text: v_x = 1 m/s, v_y = 0.5 m/s, v_phi = 43.63 rad/s.
    times = np.linspace(0, 0.02, 20001)
    mean_rate = np.trapezoid(trajectory.evaluate(times)[1], times, axis=0) / 0.02
    np.testing.assert_allclose(mean_rate, [1.0, 0.5, 43.63], rtol=1e-4)


def test_eq25_literal_ends_at_70_degrees():
    pose, _, _ = tr.paper_eq25_literal().evaluate([0.02])
    np.testing.assert_allclose(pose[0], [0.020, 0.010, 70 * DEG])


def test_speed_factor_scales_time():
    base, slow = tr.paper(), tr.paper(speed=0.5)
    assert slow.duration == pytest.approx(2 * base.duration)
    t = np.linspace(0, 0.02, 11)
    p1, v1, a1 = base.evaluate(t)
    p2, v2, a2 = slow.evaluate(2 * t)
    np.testing.assert_allclose(p2, p1)
    np.testing.assert_allclose(v2, v1 / 2)
    np.testing.assert_allclose(a2, a1 / 4)


def test_circle_and_multisine_start_at_rest():
    for trajectory in (tr.Circle(), tr.MultiSine()):
        _, rate, _ = trajectory.evaluate([0.0])
        np.testing.assert_allclose(rate, 0.0, atol=1e-15)


def test_workspace_check_names_time_and_pose():
    robot = PRRRobot.default()
    tr.check_trajectory(robot, tr.paper())
    far = tr.PointToPoint(end=(0.2, 0.0, 10 * DEG))
    with pytest.raises(tr.TrajectoryError, match=r"at t = [0-9.]+ s: pose X = \(x=[-0-9.]+ mm"):
        tr.check_trajectory(robot, far)


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: tr.PointToPoint(move_time=0.0), "move_time = 0.0 is not allowed"),
        (lambda: tr.PointToPoint(profile="cubic"), "profile = 'cubic' is not allowed"),
        (lambda: tr.paper(speed=-1.0), "speed = -1.0 is not allowed"),
        (lambda: tr.Circle(radius=0.0), "radius = 0.0 is not allowed"),
    ],
)
def test_bad_trajectory_settings(make, message):
    with pytest.raises(ValueError, match=message):
        make()
