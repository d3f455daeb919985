"""MuJoCo as the plant of the sampled-data loop (``sim.plant=mujoco``).

One MuJoCo step per control period with MuJoCo's RK4 (Euler and implicitfast lag by about
``v dt / 2``: not accurate enough here), the loop constraints stiff but resolvable: ``solref``
time constant of two steps, ``solimp`` 0.9999. The controller measures MuJoCo's own slider
joint state (through the same sensor model); our kinematics only check the run's health
(workspace, singularities). The largest loop-closure residual is reported as a health
metric. The loop itself is :func:`prr_experiments.sim.stepped_plants.run_stepped_loop`, shared with
the scipy reference plant.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from prr_experiments.robot import PRRRobot
from prr_experiments.sim.mujoco.mjcf import build_mjcf, joint_state
from prr_experiments.sim.records import PlantModel

try:
    import mujoco
except ImportError as error:  # pragma: no cover - exercised only without the extra
    raise ImportError(
        "sim.plant = 'mujoco' needs the mujoco package: pip install 'prr-experiments[mujoco]'"
    ) from error

#: solref time constant in control periods (MuJoCo recommends at least 2 steps).
TIME_CONSTANT_STEPS = 2.0


class MujocoPlant:
    """A MuJoCo model of ``robot`` stepping once per control period (a
    :class:`~prr_experiments.sim.stepped_plants.Plant`).

    Parameters
    ----------
    robot : PRRRobot
        Geometry and parameters; the platform's mass and inertia come from the payload.
    plant : PlantModel
        The true plant: ``payload`` (the platform's mass and inertia are ``theta[0]`` and
        ``theta[1]``, payload included, changed at ``step_index``), the viscous friction of each
        slider (its joint damping), the disturbance (held forces on the slider joints and the
        platform's joints). Coulomb, Stribeck and LuGre friction and actuator lag are not
        modelled here (``prepare_run`` refuses them).
    initial_state : array_like, shape (6,) or (9,)
        ``(X, X_dot, ...)`` at the first sample.
    period : float
        Control period (s), MuJoCo's time step.
    """

    def __init__(self, robot: PRRRobot, plant: PlantModel, initial_state, period: float):
        self.robot = robot
        self.payload = plant.payload
        self.disturbance = plant.disturbance
        payload = plant.payload
        self.ratio = robot.parameters.transmission_ratio
        loaded = replace(
            robot,
            parameters=replace(
                robot.parameters,
                platform_mass=float(payload.theta_before[0]),
                platform_inertia=float(payload.theta_before[1]),
            ),
        )
        xml = build_mjcf(loaded, timestep=period, solref=(TIME_CONSTANT_STEPS * period, 1.0))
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
        self.platform_dof = np.array(
            [
                self.model.jnt_dofadr[joint(name).id]
                for name in ("platform_x", "platform_y", "platform_phi")
            ]
        )
        self.model.dof_damping[self.slider_dof] = plant.friction.viscous
        self.set_state(initial_state[:3], initial_state[3:6])
        self.residuals = [self.residual()]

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

    def joint_state(self) -> np.ndarray:
        # The controller measures MuJoCo's own slider joints, not our kinematics.
        slider_q = self.data.qpos[self.slider_qpos]
        slider_q_dot = self.data.qvel[self.slider_dof]
        return np.concatenate([slider_q, slider_q_dot])

    def advance(self, k: int, start: np.ndarray, target: np.ndarray) -> bool:
        """Hold the motors' slider forces ``target`` (N) for one period (MuJoCo's ``ctrl`` is
        the motor torque, ``force / (2 pi / l)``; actuator lag is not modelled here, so
        ``start`` equals ``target``); records the largest loop residual."""
        if k == self.payload.step_index and self.payload.step_index > 0:
            self.set_platform(self.payload.theta_after[0], self.payload.theta_after[1])
        self.data.ctrl[:] = np.asarray(target) / self.ratio
        # The platform's joints are x, y and phi, so the wrench is their generalized force.
        self.data.qfrc_applied[:] = 0.0
        self.data.qfrc_applied[self.slider_dof] = self.disturbance.slider_force[k]
        self.data.qfrc_applied[self.platform_dof] = self.disturbance.platform_wrench[k]
        mujoco.mj_step(self.model, self.data)
        self.residuals.append(self.residual())
        return True

    def residual(self) -> float:
        """Largest loop-closure constraint violation now (m)."""
        count = self.data.nefc
        return float(np.max(np.abs(self.data.efc_pos[:count]))) if count else 0.0

    def metadata(self, samples: int) -> dict:
        """What a run on this plant reports beside the signals."""
        return {
            "integrator": "mujoco_rk4",
            "substeps": 1,
            "plant": "mujoco",
            "constraint_residual_max_m": float(np.max(self.residuals[: max(samples, 1)])),
        }
