"""MuJoCo as the plant of the sampled-data loop (``sim.plant=mujoco``).

One MuJoCo step per control period with MuJoCo's RK4 (Euler and implicitfast lag by about
``v dt / 2``: not accurate enough here), the loop constraints stiff but resolvable: ``solref``
time constant of two steps, ``solimp`` 0.9999. The controller measures MuJoCo's own slider
joint state (through the same sensor model); our kinematics only check the run's health
(workspace, singularities). The largest loop-closure residual is reported as a health
metric. The loop itself is :func:`prr_experiments.sim.reference.run_stepped_loop`, shared with
the scipy reference plant.
"""

from __future__ import annotations

import numpy as np

from prr_experiments.control.layout import (
    O_TORQUE,
)
from prr_experiments.mujoco.mjcf import build_mjcf, joint_state
from prr_experiments.robot import PRRRobot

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


class SteppedMujocoPlant(MujocoPlant):
    """:class:`MujocoPlant` with the interface of
    :func:`prr_experiments.sim.reference.run_stepped_loop` and a payload step."""

    def __init__(self, robot, period, theta_before, theta_after, step_index, initial_state):
        super().__init__(
            robot, period, theta_before[0] - robot.theta[0], theta_before[1] - robot.theta[1]
        )
        self.theta_after, self.step_index = theta_after, step_index
        self.set_state(initial_state[:3], initial_state[3:])
        self.residuals = [self.residual()]

    def joint_state(self) -> np.ndarray:
        # The controller measures MuJoCo's own slider joints, not our kinematics.
        return np.concatenate(self.sliders())

    def advance(self, k: int, output: np.ndarray) -> bool:
        if k == self.step_index and self.step_index > 0:
            self.set_platform(self.theta_after[0], self.theta_after[1])
        self.residuals.append(self.step(output[O_TORQUE : O_TORQUE + 3]))
        return True
