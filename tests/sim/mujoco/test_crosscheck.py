"""MuJoCo builds its own mass matrix, bias forces and constraint Jacobians from a body tree:
agreeing with it checks our derivation independently (issue 7)."""

import numpy as np
import pytest

mujoco = pytest.importorskip("mujoco")

from prr_experiments import trajectories as tr  # noqa: E402
from prr_experiments.control import EstimatorSettings, as_controller  # noqa: E402
from prr_experiments.robot import PRRRobot, RobotParameters  # noqa: E402
from prr_experiments.sim import PayloadSettings, SimSettings, simulate  # noqa: E402
from prr_experiments.sim.mujoco.mjcf import build_mjcf, joint_state  # noqa: E402


def _random_states(count, seed=0):
    rng = np.random.default_rng(seed)
    for _ in range(count):
        pose = np.array(
            [rng.uniform(-0.03, 0.04), rng.uniform(-0.03, 0.03), rng.uniform(-0.3, 1.4)]
        )
        rate = np.array([rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-90, 90)])
        torque = rng.uniform(-20, 20, 3)
        yield pose, rate, torque


def _model(robot, **kwargs):
    model = mujoco.MjModel.from_xml_string(build_mjcf(robot, **kwargs))
    model.opt.jacobian = mujoco.mjtJacobian.mjJAC_DENSE
    return model, mujoco.MjData(model)


def _exact_acceleration(model, data):
    """Solve M qacc = f + J^T lambda, J qacc = a_ref exactly from MuJoCo's own quantities."""
    mass = np.zeros((model.nv, model.nv))
    mujoco.mj_fullM(model, data, mass)
    jac = np.array(data.efc_J).reshape(-1, model.nv)[: data.nefc]
    reference = np.array(data.efc_aref[: data.nefc])
    planar = np.linalg.norm(jac, axis=1) > 1e-12  # the connects' z rows are empty
    jac, reference = jac[planar], reference[planar]
    force = data.qfrc_actuator + data.qfrc_passive - data.qfrc_bias
    rows = jac.shape[0]
    system = np.block([[mass, -jac.T], [jac, np.zeros((rows, rows))]])
    return np.linalg.solve(system, np.concatenate([force, reference]))[: model.nv]


@pytest.mark.parametrize("payload", [0.0, 1.5])
def test_platform_acceleration_agrees_with_mujoco(payload):
    robot = PRRRobot.default()
    model, data = _model(robot, payload_mass=payload, payload_inertia=0.3 * payload * 0.01)
    theta = robot.parameters.with_payload(payload, 0.3 * payload * 0.01).theta()
    worst_exact = worst_plain = 0.0
    for pose, rate, torque in _random_states(40, seed=int(payload * 10)):
        qpos, qvel = joint_state(robot, pose, rate)
        data.qpos[:], data.qvel[:], data.ctrl[:] = qpos, qvel, torque
        mujoco.mj_forward(model, data)
        assert np.max(np.abs(data.efc_pos[: data.nefc])) < 1e-14  # a consistent state
        ours = robot.forward_dynamics(pose, rate, robot.actuator_force(torque), theta)
        scale = np.max(np.abs(ours))
        worst_exact = max(
            worst_exact, np.max(np.abs(_exact_acceleration(model, data)[:3] - ours)) / scale
        )
        worst_plain = max(worst_plain, np.max(np.abs(data.qacc[:3] - ours)) / scale)
    assert worst_exact < 1e-8
    assert worst_plain < 1e-3


def test_default_solimp_is_not_accurate_enough():
    """Why build_mjcf sets solimp 0.9999: MuJoCo's default softness errs by percents."""
    robot = PRRRobot.default()
    model, data = _model(robot, solimp=(0.9, 0.95, 0.001), solref=(0.02, 1.0))
    pose, rate, torque = next(_random_states(1, seed=3))
    qpos, qvel = joint_state(robot, pose, rate)
    data.qpos[:], data.qvel[:], data.ctrl[:] = qpos, qvel, torque
    mujoco.mj_forward(model, data)
    ours = robot.forward_dynamics(pose, rate, robot.actuator_force(torque))
    assert np.max(np.abs(data.qacc[:3] - ours)) / np.max(np.abs(ours)) > 1e-2


def test_free_motion_matches_ours_over_20_ms():
    robot = PRRRobot(parameters=RobotParameters(viscous_friction=0.0))
    dt = 1e-5
    model, data = _model(robot, timestep=dt, solref=(2 * dt, 1.0))
    pose, rate = np.array([0.0, 0.0, np.deg2rad(10)]), np.array([1.0, -0.5, 40.0])
    qpos, qvel = joint_state(robot, pose, rate)
    data.qpos[:], data.qvel[:] = qpos, qvel
    mujoco.mj_forward(model, data)
    mass = np.zeros((model.nv, model.nv))

    def energy():
        mujoco.mj_fullM(model, data, mass)
        return 0.5 * data.qvel @ mass @ data.qvel

    start_energy = energy()
    assert start_energy == pytest.approx(robot.kinetic_energy(pose, rate), rel=1e-12)
    residual = 0.0
    for _ in range(2000):
        mujoco.mj_step(model, data)
        residual = max(residual, np.max(np.abs(data.efc_pos[: data.nefc])))
    # Ours over the same 20 ms (RK4 at the same step).
    state = np.concatenate([pose, rate])
    for _ in range(2000):

        def derivative(s):
            return np.concatenate([s[3:], robot.forward_dynamics(s[:3], s[3:], np.zeros(3))])

        k1 = derivative(state)
        k2 = derivative(state + dt / 2 * k1)
        k3 = derivative(state + dt / 2 * k2)
        k4 = derivative(state + dt * k3)
        state = state + dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    assert residual < 1e-9  # loop closure held (m)
    assert abs(energy() - start_energy) / start_energy < 1e-6
    np.testing.assert_allclose(data.qpos[:3], state[:3], atol=1e-8)


@pytest.mark.parametrize("payload", [PayloadSettings(), PayloadSettings(mass=1.0, step_time=0.01)])
def test_mujoco_plant_reproduces_the_paper_run(payload):
    robot = PRRRobot.default()
    results = {}
    for plant in ("model", "mujoco"):
        controller = as_controller(robot, estimator=EstimatorSettings(mode="none"))
        results[plant] = simulate(robot, controller, tr.paper(), SimSettings(plant=plant), payload)
        assert results[plant].ok
    mine, theirs = results["model"], results["mujoco"]
    assert theirs.metadata["plant"] == "mujoco"
    assert theirs.metadata["constraint_residual_max_m"] < 1e-6
    difference = np.max(np.abs(mine.pose - theirs.pose), axis=0)
    controller_error = np.max(np.abs(mine.pose_error), axis=0)
    assert np.all(difference < 1e-3 * controller_error), (difference, controller_error)
