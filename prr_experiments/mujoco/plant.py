"""MuJoCo as the plant of the sampled-data loop (``sim.plant=mujoco``).

One MuJoCo step per control period with MuJoCo's RK4 (Euler and implicitfast lag by about
``v dt / 2``: not accurate enough here), the loop constraints stiff but resolvable: ``solref``
time constant of two steps, ``solimp`` 0.9999. The controller measures MuJoCo's own slider
joint state (through the same sensor model); our kinematics only check the run's health
(workspace, singularities). The largest loop-closure residual is reported as a health metric.
"""

from __future__ import annotations

import numpy as np

from prr_experiments.control.layout import (
    O_TORQUE,
    P_DT,
)
from prr_experiments.mujoco.mjcf import build_mjcf, joint_state
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import loop

try:
    import mujoco
except ImportError as error:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "sim.plant = 'mujoco' needs the mujoco package: pip install 'prr-experiments[mujoco]'"
    ) from error

#: solref time constant in control periods (MuJoCo recommends at least 2 steps).
TIME_CONSTANT_STEPS = 2.0


class MujocoPlant:
    """A MuJoCo model of ``robot`` stepping once per control period."""

    def __init__(self, robot: PRRRobot, period: float, payload_mass=0.0, payload_inertia=0.0):
        self.robot = robot
        xml = build_mjcf(
            robot,
            payload_mass,
            payload_inertia,
            timestep=period,
            solref=(TIME_CONSTANT_STEPS * period, 1.0),
        )
        self.model = mujoco.MjModel.from_xml_string(xml)
        self.data = mujoco.MjData(self.model)
        joint = self.model.joint
        self.slider_qpos = np.array(
            [self.model.jnt_qposadr[joint(f"slider{i}").id] for i in (1, 2, 3)]
        )
        self.slider_dof = np.array(
            [self.model.jnt_dofadr[joint(f"slider{i}").id] for i in (1, 2, 3)]
        )
        self.platform = self.model.body("platform").id

    def set_state(self, pose, pose_rate) -> None:
        qpos, qvel = joint_state(self.robot, pose, pose_rate)
        self.data.qpos[:] = qpos
        self.data.qvel[:] = qvel
        mujoco.mj_forward(self.model, self.data)

    def set_platform(self, mass: float, inertia: float) -> None:
        """Change the platform's mass and inertia (a payload step)."""
        self.model.body_mass[self.platform] = mass
        self.model.body_inertia[self.platform] = inertia
        # mj_setConst works at qpos0 in ``data``: keep the state across it.
        qpos, qvel = self.data.qpos.copy(), self.data.qvel.copy()
        mujoco.mj_setConst(self.model, self.data)
        self.data.qpos[:], self.data.qvel[:] = qpos, qvel
        mujoco.mj_forward(self.model, self.data)

    def platform_state(self) -> np.ndarray:
        return np.concatenate([self.data.qpos[:3], self.data.qvel[:3]])

    def sliders(self) -> tuple[np.ndarray, np.ndarray]:
        return self.data.qpos[self.slider_qpos].copy(), self.data.qvel[self.slider_dof].copy()

    def step(self, torque) -> float:
        """Hold ``torque`` (N*m) for one period; returns the largest loop residual (m)."""
        self.data.ctrl[:] = torque
        mujoco.mj_step(self.model, self.data)
        return self.residual()

    def residual(self) -> float:
        count = self.data.nefc
        return float(np.max(np.abs(self.data.efc_pos[:count]))) if count else 0.0


def run_mujoco_loop(
    robot,
    limits,
    strokes,
    theta_before,
    theta_after,
    step_index,
    initial_state,
    sensor,
    noise,
    control_geom,
    control_length,
    params,
    state,
    references,
    logs,
):
    """Same contract as :func:`prr_experiments.sim.loop.run_closed_loop`; returns
    ``(status, samples_done, detail, leg, residuals)``."""
    log_output = logs[2]
    period = params[P_DT]
    n = references.shape[0]
    plant = MujocoPlant(
        robot, period, theta_before[0] - robot.theta[0], theta_before[1] - robot.theta[1]
    )
    plant.set_state(initial_state[:3], initial_state[3:])
    residuals = np.zeros(n)
    residuals[0] = plant.residual()
    geom, length = robot.packed_geometry, robot.link_length
    for k in range(n):
        plant_state = np.ascontiguousarray(plant.platform_state())
        # The controller measures MuJoCo's own slider joints, not our kinematics.
        joint_state = np.concatenate(plant.sliders())
        status, detail, leg = loop.control_sample(
            k,
            geom,
            length,
            limits,
            strokes,
            plant_state,
            joint_state,
            sensor,
            noise,
            control_geom,
            control_length,
            params,
            state,
            references,
            *logs,
        )
        if status != loop.RUN_COMPLETED:
            return status, k, detail, leg, residuals[:k]
        if k == n - 1:
            break
        if k == step_index and step_index > 0:
            plant.set_platform(theta_after[0], theta_after[1])
        residuals[k + 1] = plant.step(log_output[k, O_TORQUE : O_TORQUE + 3])
    return loop.RUN_COMPLETED, n, loop.DETAIL_NONE, -1, residuals
