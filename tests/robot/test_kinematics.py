import numpy as np
import pytest
from hypothesis import given, settings

from prr_experiments.robot import (
    ForwardKinematicsError,
    GuideSingularityError,
    KinematicsError,
    PlatformSingularityError,
    PRRRobot,
    RobotGeometry,
    StrokeLimitError,
    UnreachablePoseError,
)
from tests.conftest import pose_rates, workspace_poses
from tests.robot.independent_geometry import body_positions

DEG = np.pi / 180


def test_spec_known_answers(robot: PRRRobot):
    # SPEC 3.1 known answers for the default preset, to 1e-3 mm.
    np.testing.assert_allclose(robot.inverse_kinematics([0, 0, 10 * DEG]) * 1e3, 137.787, atol=1e-3)
    np.testing.assert_allclose(
        robot.inverse_kinematics([0.020, 0.010, 60 * DEG]) * 1e3,
        [206.488, 194.631, 166.912],
        atol=1e-3,
    )


def test_inverse_kinematics_closes_every_loop(any_robot: PRRRobot):
    pose = np.array([0.011, -0.007, 35 * DEG])
    q = any_robot.inverse_kinematics(pose)
    sliders, joints, _, _ = body_positions(any_robot.geometry, pose, q)
    np.testing.assert_allclose(
        np.linalg.norm(joints - sliders, axis=1), any_robot.geometry.link_lengths, rtol=1e-14
    )


def _numeric_jacobian(robot, pose, step=1e-7):
    columns = []
    for k in range(3):
        offset = np.zeros(3)
        offset[k] = step
        columns.append(
            (robot.inverse_kinematics(pose + offset) - robot.inverse_kinematics(pose - offset))
            / (2 * step)
        )
    return np.column_stack(columns)


def _check_velocity_maps(robot, pose, pose_rate):
    jac = robot.jacobian(pose)
    np.testing.assert_allclose(jac, _numeric_jacobian(robot, pose), rtol=1e-6, atol=1e-8)
    # Time derivatives along X(t) = X + t X_dot, by central differences of the closed forms.
    step = 1e-7
    ahead, behind = pose + step * pose_rate, pose - step * pose_rate
    np.testing.assert_allclose(
        robot.jacobian_rate(pose, pose_rate),
        (robot.jacobian(ahead) - robot.jacobian(behind)) / (2 * step),
        rtol=1e-5,
        atol=1e-6,
    )
    maps = robot.link_velocity_maps(pose, pose_rate)
    maps_ahead = robot.link_velocity_maps(ahead, pose_rate)
    maps_behind = robot.link_velocity_maps(behind, pose_rate)
    for name in ("centre", "spin"):
        np.testing.assert_allclose(
            maps[f"{name}_rate"],
            (maps_ahead[name] - maps_behind[name]) / (2 * step),
            rtol=1e-5,
            atol=1e-6,
        )

    # The maps themselves against positions from the independent reference geometry.
    def positions(p):
        return body_positions(robot.geometry, p, robot.inverse_kinematics(p, check=False))

    _, _, centres_ahead, angles_ahead = positions(ahead)
    _, _, centres_behind, angles_behind = positions(behind)
    np.testing.assert_allclose(
        maps["centre"] @ pose_rate,
        (centres_ahead - centres_behind) / (2 * step),
        rtol=1e-6,
        atol=1e-8,
    )
    np.testing.assert_allclose(
        maps["spin"] @ pose_rate, (angles_ahead - angles_behind) / (2 * step), rtol=1e-6, atol=1e-7
    )


def test_closed_form_jacobians_match_finite_differences(any_robot: PRRRobot):
    _check_velocity_maps(any_robot, np.array([0.02, 0.01, 60 * DEG]), np.array([0.7, -0.4, 30.0]))


@settings(max_examples=40, deadline=None)
@given(pose=workspace_poses(), pose_rate=pose_rates())
def test_closed_form_jacobians_on_random_poses(any_robot: PRRRobot, pose, pose_rate):
    _check_velocity_maps(any_robot, pose, pose_rate)


def test_forward_kinematics_inverts_inverse_kinematics_on_a_grid(robot: PRRRobot):
    guess = np.array([0.0, 0.0, 10 * DEG])
    worst = 0.0
    for x in np.linspace(-0.03, 0.04, 8):
        for y in np.linspace(-0.03, 0.03, 7):
            for phi in np.linspace(-20, 80, 11) * DEG:
                pose = np.array([x, y, phi])
                q = robot.inverse_kinematics(pose)
                solved = robot.forward_kinematics(q, guess)
                worst = max(worst, np.max(np.abs(solved - pose)))
    assert worst < 1e-10


@settings(max_examples=60, deadline=None)
@given(pose=workspace_poses())
def test_forward_kinematics_on_random_poses(any_robot: PRRRobot, pose):
    q = any_robot.inverse_kinematics(pose)
    np.testing.assert_allclose(
        any_robot.forward_kinematics(q, pose + [0.003, -0.002, 0.05]), pose, atol=1e-10
    )


def test_unreachable_pose_raises_its_own_error(robot: PRRRobot):
    with pytest.raises(UnreachablePoseError, match=r"unreachable: leg \d cannot span"):
        robot.inverse_kinematics([0.5, 0.0, 0.0])


def _edge_of_reach(robot):
    """Largest y (x = 0, phi = 10 deg) still reachable: leg 1's link turns perpendicular there."""
    low, high = 0.0, 0.2
    for _ in range(60):
        middle = 0.5 * (low + high)
        try:
            robot.inverse_kinematics([0.0, middle, 10 * DEG], check=False)
            low = middle
        except UnreachablePoseError:
            high = middle
    return low


def test_guide_singularity_raises_its_own_error(robot: PRRRobot):
    pose = [0.0, _edge_of_reach(robot) - 1e-5, 10 * DEG]
    measures, _ = robot.singularity_measures(pose)
    assert measures[0] < robot.guide_singularity_threshold
    with pytest.raises(GuideSingularityError, match="link 1 is nearly perpendicular to its guide"):
        robot.inverse_kinematics(pose)
    with pytest.raises(GuideSingularityError):
        robot.check_pose(pose)


def _concurrent_links_robot():
    """Guides at 45 deg to the radii, so at X = 0 all three links point at the centroid."""
    angles = np.deg2rad([90.0, 210.0, 330.0])
    radial = np.c_[np.cos(angles), np.sin(angles)]
    joints = 0.05 * radial
    link_length = 0.2
    guide_points = joints + link_length * radial
    quarter = np.pi / 4
    directions = np.c_[np.cos(angles + quarter), np.sin(angles + quarter)]
    return PRRRobot(RobotGeometry(guide_points, directions, joints, link_length))


def test_platform_singularity_raises_its_own_error():
    robot = _concurrent_links_robot()
    pose = np.zeros(3)
    np.testing.assert_allclose(robot.inverse_kinematics(pose, check=False), 0.0, atol=1e-15)
    measures, conditioning = robot.singularity_measures(pose)
    assert np.all(measures > 0.7)  # not a guide singularity
    assert conditioning < 1e-12
    with pytest.raises(PlatformSingularityError, match="platform can move with the sliders locked"):
        robot.inverse_kinematics(pose)
    # Away from it the same robot is fine: the threshold, not the robot, decides.
    robot.check_pose([0.0, 0.0, 20 * DEG])


def test_error_kinds_are_distinct():
    kinds = {
        UnreachablePoseError,
        GuideSingularityError,
        PlatformSingularityError,
        StrokeLimitError,
    }
    for kind in kinds:
        assert issubclass(kind, KinematicsError)
        assert not any(issubclass(kind, other) for other in kinds - {kind})


def test_stroke_limits_are_enforced():
    geometry = RobotGeometry.default()
    limited = PRRRobot(
        RobotGeometry(
            geometry.guide_points,
            geometry.guide_directions,
            geometry.platform_joints,
            geometry.link_length,
            stroke_limits=[[0.1, 0.2]] * 3,
        )
    )
    limited.check_pose([0.0, 0.0, 10 * DEG])
    with pytest.raises(
        StrokeLimitError, match=r"slider 1 at 0.206488 m, outside its stroke \[0.1, 0.2\]"
    ):
        limited.check_pose([0.02, 0.01, 60 * DEG])


def test_forward_kinematics_reports_failure_instead_of_a_wrong_pose(robot: PRRRobot):
    # Slider positions no pose satisfies: every leg far beyond the reachable set.
    with pytest.raises(ForwardKinematicsError, match="forward kinematics failed"):
        robot.forward_kinematics([1.0, -1.0, 1.0], np.array([0.0, 0.0, 10 * DEG]))
