import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from prr_experiments.robot import PRRRobot, RobotParameters
from prr_experiments.robot.dynamics import new_state_terms, state_terms_into
from prr_experiments.robot.fused_dynamics import mass_and_bias_into
from tests.conftest import pose_rates, workspace_poses
from tests.robot.independent_geometry import body_positions

DEG = np.pi / 180
POSE = np.array([0.012, -0.004, 40 * DEG])
RATE = np.array([0.8, -0.5, 35.0])
ACCEL = np.array([150.0, -80.0, 6000.0])


def _joint_state(robot, pose, pose_rate, pose_accel):
    jac = robot.jacobian(pose)
    q = robot.inverse_kinematics(pose)
    q_dot = jac @ pose_rate
    q_ddot = jac @ pose_accel + robot.jacobian_rate(pose, pose_rate) @ pose_rate
    return q, q_dot, q_ddot


def _check_regressor_identities(robot, pose, pose_rate, pose_accel, rng):
    theta = robot.theta
    q, q_dot, q_ddot = _joint_state(robot, pose, pose_rate, pose_accel)
    force = robot.inverse_dynamics(pose, pose_rate, pose_accel)
    scale = np.max(np.abs(force)) + 1.0
    # Y(q, q_dot, q_dot, q_ddot) theta is the inverse dynamics.
    regressor = robot.regressor(q, q_dot, q_dot, q_ddot, guess=pose)
    np.testing.assert_allclose(regressor @ theta, force, atol=1e-10 * scale)
    # ... and H u_dot + C u + F_v u for any u, u_dot.
    inertia = robot.joint_inertia(q, guess=pose)
    coriolis = robot.coriolis(q, q_dot, guess=pose)
    u, u_dot = rng.normal(size=3), 100 * rng.normal(size=3)
    expected = inertia @ u_dot + coriolis @ u + theta[5] * u
    np.testing.assert_allclose(
        robot.regressor(q, q_dot, u, u_dot, guess=pose) @ theta,
        expected,
        atol=1e-10 * (np.max(np.abs(expected)) + 1.0),
    )
    # Joint-space model is the platform-space one.
    np.testing.assert_allclose(
        inertia @ q_ddot + coriolis @ q_dot + theta[5] * q_dot, force, atol=1e-10 * scale
    )
    # Forward dynamics inverts inverse dynamics.
    np.testing.assert_allclose(
        robot.forward_dynamics(pose, pose_rate, force), pose_accel, rtol=1e-9, atol=1e-9
    )


def test_regressor_times_theta_is_inverse_dynamics(robot: PRRRobot):
    _check_regressor_identities(robot, POSE, RATE, ACCEL, np.random.default_rng(0))


@settings(max_examples=40, deadline=None)
@given(
    pose=workspace_poses(),
    pose_rate=pose_rates(),
    pose_accel=st.tuples(st.floats(-400, 400), st.floats(-400, 400), st.floats(-2e4, 2e4)).map(
        np.array
    ),
    seed=st.integers(0, 2**32 - 1),
)
def test_regressor_identities_on_random_states(any_robot, pose, pose_rate, pose_accel, seed):
    _check_regressor_identities(any_robot, pose, pose_rate, pose_accel, np.random.default_rng(seed))


def _check_inertia_properties(robot, pose, pose_rate):
    q, q_dot, _ = _joint_state(robot, pose, pose_rate, np.zeros(3))
    inertia = robot.joint_inertia(q, guess=pose)
    np.testing.assert_allclose(inertia, inertia.T, rtol=1e-12, atol=1e-12)
    assert np.linalg.eigvalsh(inertia).min() > 0
    # H_dot by an independent central difference along X(t) = X + t X_dot.
    step = 1e-7

    def inertia_at(p):
        return robot.joint_inertia(robot.inverse_kinematics(p, check=False), guess=p)

    inertia_rate = (inertia_at(pose + step * pose_rate) - inertia_at(pose - step * pose_rate)) / (
        2 * step
    )
    coriolis = robot.coriolis(q, q_dot, guess=pose)
    skew = inertia_rate - 2 * coriolis
    np.testing.assert_allclose(skew, -skew.T, atol=1e-6 * (np.max(np.abs(inertia_rate)) + 1.0))


def test_inertia_is_symmetric_positive_definite_and_skew_property(robot: PRRRobot):
    _check_inertia_properties(robot, POSE, RATE)


@settings(max_examples=40, deadline=None)
@given(pose=workspace_poses(), pose_rate=pose_rates())
def test_inertia_properties_on_random_states(robot, pose, pose_rate):
    _check_inertia_properties(robot, pose, pose_rate)


def test_mass_matrix_matches_kinetic_energy_of_independent_bodies(any_robot: PRRRobot):
    """``X_dot^T M X_dot / 2`` equals the energy summed body by body from finite differences."""
    parameters = any_robot.parameters
    step = 1e-7

    def positions(p):
        return body_positions(any_robot.geometry, p, any_robot.inverse_kinematics(p, check=False))

    ahead, behind = positions(POSE + step * RATE), positions(POSE - step * RATE)
    slider_rate = (ahead[0] - behind[0]) / (2 * step)
    centre_rate = (ahead[2] - behind[2]) / (2 * step)
    spin = (ahead[3] - behind[3]) / (2 * step)
    energy = 0.5 * (
        parameters.platform_mass * RATE[:2] @ RATE[:2]
        + parameters.platform_inertia * RATE[2] ** 2
        + parameters.link_mass * np.sum(centre_rate**2)
        + parameters.link_inertia * np.sum(spin**2)
        + parameters.slider_effective_mass * np.sum(slider_rate**2)
    )
    np.testing.assert_allclose(any_robot.kinetic_energy(POSE, RATE), energy, rtol=1e-7)


def test_prediction_regressors(robot: PRRRobot):
    """``Y_H theta = H q_dot``, ``Y_T theta = C^T q_dot``, ``Y_v theta = F_v q_dot`` and
    ``d/dt(Y_H theta) - Y_T theta + Y_v theta`` is the inverse dynamics."""
    theta = robot.theta
    q, q_dot, q_ddot = _joint_state(robot, POSE, RATE, ACCEL)
    momentum, transpose, friction = robot.prediction_regressors(q, q_dot, guess=POSE)
    inertia = robot.joint_inertia(q, guess=POSE)
    coriolis = robot.coriolis(q, q_dot, guess=POSE)
    np.testing.assert_allclose(momentum @ theta, inertia @ q_dot, rtol=1e-12)
    np.testing.assert_allclose(transpose @ theta, coriolis.T @ q_dot, rtol=1e-10, atol=1e-10)
    np.testing.assert_allclose(friction @ theta, theta[5] * q_dot, rtol=1e-14)
    # Along the motion X(t) = X + t X_dot + t^2 X_ddot / 2, by a central difference.
    step = 1e-7

    def momentum_at(t):
        pose = POSE + t * RATE + 0.5 * t**2 * ACCEL
        rate = RATE + t * ACCEL
        qq, qq_dot, _ = _joint_state(robot, pose, rate, ACCEL)
        return robot.prediction_regressors(qq, qq_dot, guess=pose)[0] @ theta

    momentum_rate = (momentum_at(step) - momentum_at(-step)) / (2 * step)
    force = robot.inverse_dynamics(POSE, RATE, ACCEL)
    np.testing.assert_allclose(
        momentum_rate - transpose @ theta + friction @ theta,
        force,
        rtol=1e-6,
        atol=1e-6 * np.abs(force).max(),
    )


def _rk4_free_motion(robot, pose, pose_rate, dt, steps):
    state = np.concatenate([pose, pose_rate])
    zero = np.zeros(3)

    def derivative(s):
        return np.concatenate([s[3:], robot.forward_dynamics(s[:3], s[3:], zero)])

    for _ in range(steps):
        k1 = derivative(state)
        k2 = derivative(state + 0.5 * dt * k1)
        k3 = derivative(state + 0.5 * dt * k2)
        k4 = derivative(state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return state


def test_kinetic_energy_is_conserved_in_free_motion():
    robot = PRRRobot(parameters=RobotParameters(viscous_friction=0.0))
    pose = np.array([0.0, 0.0, 10 * DEG])
    pose_rate = np.array([1.0, -0.5, 40.0])  # phi turns 54 deg in the 20 ms
    energy_start = robot.kinetic_energy(pose, pose_rate)
    state = _rk4_free_motion(robot, pose, pose_rate, dt=1e-5, steps=2000)  # 20 ms
    energy_end = robot.kinetic_energy(state[:3], state[3:])
    assert np.linalg.norm(state[:2] - pose[:2]) > 1e-3  # it really moved
    assert abs(energy_end - energy_start) / energy_start < 1e-9


def test_friction_dissipates_energy():
    robot = PRRRobot(parameters=RobotParameters(viscous_friction=50.0))
    pose = np.array([0.0, 0.0, 10 * DEG])
    pose_rate = np.array([0.5, -0.3, 10.0])
    state = _rk4_free_motion(robot, pose, pose_rate, dt=1e-5, steps=500)
    assert robot.kinetic_energy(state[:3], state[3:]) < robot.kinetic_energy(pose, pose_rate)


@settings(max_examples=40, deadline=None)
@given(pose=workspace_poses(), pose_rate=pose_rates(), seed=st.integers(0, 2**32 - 1))
@example(pose=np.array([0.0, 0.0, 0.3]), pose_rate=np.array([2e-158, 0.0, 0.0]), seed=7)
def test_fused_plant_terms_equal_the_inertia_basis(any_robot, pose, pose_rate, seed):
    """The plant's one-pass ``M`` and ``N X_dot`` are the basis sums contracted with theta."""
    theta = any_robot.theta * np.random.default_rng(seed).uniform(0.5, 2.0, size=6)
    terms = new_state_terms()
    status, _, _ = state_terms_into(any_robot.geometry_record, pose, pose_rate, terms)
    assert status == 0
    mass_reference = np.tensordot(theta[:5], terms.mass_basis, axes=1)
    bias_reference = np.tensordot(theta[:5], terms.bias_basis, axes=1) @ pose_rate
    jac, mass, bias = np.empty((3, 3)), np.empty((3, 3)), np.empty(3)
    assert (
        mass_and_bias_into(any_robot.geometry_record, theta, pose, pose_rate, jac, mass, bias) == 0
    )
    np.testing.assert_allclose(jac, terms.jacobian, rtol=1e-13, atol=1e-12)
    scale = np.abs(mass_reference).max()
    np.testing.assert_allclose(mass, mass_reference, rtol=1e-12, atol=1e-13 * scale)
    bias_scale = np.abs(np.tensordot(theta[:5], np.abs(terms.bias_basis), axes=1)).max()
    # The bias is quadratic in X_dot: at rates near 1e-158 its terms are subnormal floats, which
    # carry no relative precision, so the tolerance never goes below the smallest normal float.
    bias_tolerance = max(1e-12 * bias_scale * np.abs(pose_rate).max(), np.finfo(float).tiny)
    np.testing.assert_allclose(bias, bias_reference, rtol=1e-11, atol=bias_tolerance)
