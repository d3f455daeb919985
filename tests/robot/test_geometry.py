import numpy as np
import pytest

from prr_experiments.robot import PRRRobot, RobotGeometry, RobotParameters


def test_default_geometry_is_the_spec_preset():
    geometry = RobotGeometry.default()
    angles = np.deg2rad([-90.0, 30.0, 150.0])
    np.testing.assert_allclose(geometry.guide_points, 0.12 * np.c_[np.cos(angles), np.sin(angles)])
    np.testing.assert_allclose(np.linalg.norm(geometry.platform_joints, axis=1), 0.1 / np.sqrt(3))
    # Platform joints form an equilateral triangle of side a = 100 mm.
    sides = np.linalg.norm(
        geometry.platform_joints - np.roll(geometry.platform_joints, 1, 0), axis=1
    )
    np.testing.assert_allclose(sides, 0.1)
    # Each guide direction is perpendicular to its point's radius (sides of a triangle).
    np.testing.assert_allclose(
        np.sum(geometry.guide_points * geometry.guide_directions, 1), 0, atol=1e-15
    )


def test_table_1_parameters_and_reflected_inertia():
    parameters = RobotParameters()
    assert parameters.transmission_ratio == pytest.approx(2 * np.pi / 0.006)
    # m_s + J_m (2 pi / l)^2 = 0.2 + 2e-5 * (2 pi / 0.006)^2 = 22.1325 kg.
    assert parameters.slider_effective_mass == pytest.approx(0.2 + 2e-5 * (2 * np.pi / 0.006) ** 2)
    np.testing.assert_allclose(
        parameters.theta(), [2.5, 2.5 * 0.01 / 12, 0.2, 0.2 * 0.04 / 12, 22.13245422, 1.3e-4]
    )


def test_payload_adds_to_platform_only():
    base = RobotParameters()
    loaded = base.with_payload(1.0, 0.002)
    np.testing.assert_allclose(loaded.theta() - base.theta(), [1.0, 0.002, 0, 0, 0, 0])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"platform_mass": -1.0}, "platform_mass = -1.0 is not allowed"),
        ({"link_mass": 0.0}, "link_mass = 0.0 is not allowed"),
        ({"screw_lead": float("nan")}, "screw_lead = nan is not allowed"),
        ({"viscous_friction": -1e-3}, "viscous_friction = -0.001 is not allowed"),
    ],
)
def test_bad_parameters_name_key_and_value(kwargs, message):
    with pytest.raises(ValueError, match=message):
        RobotParameters(**kwargs)


def test_bad_geometry_is_rejected_with_its_key():
    good = RobotGeometry.default()
    with pytest.raises(ValueError, match="branches"):
        RobotGeometry(
            good.guide_points, good.guide_directions, good.platform_joints, 0.2, [1, 0, 1]
        )
    with pytest.raises(ValueError, match="link_length = -0.2"):
        RobotGeometry(good.guide_points, good.guide_directions, good.platform_joints, -0.2)
    with pytest.raises(ValueError, match="guide_directions"):
        RobotGeometry(good.guide_points, np.zeros((3, 2)), good.platform_joints, 0.2)
    with pytest.raises(ValueError, match=r"platform_joints has shape \(2, 2\)"):
        RobotGeometry(good.guide_points, good.guide_directions, np.zeros((2, 2)), 0.2)


def test_motor_torque_and_force_are_inverse(robot: PRRRobot):
    torque = np.array([1.0, -2.5, 8.532])
    force = robot.actuator_force(torque)
    np.testing.assert_allclose(force, torque * 2 * np.pi / 0.006)
    np.testing.assert_allclose(robot.motor_torque(force), torque)
