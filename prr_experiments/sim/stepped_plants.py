"""Plants advanced from Python one control period at a time, and the loop that drives them.

Every plant has the same interface (:class:`Plant`): its platform state, its true slider state,
and ``advance(k, force)`` holding the slider forces ``force`` (N) over the period that starts at
sample ``k``. Three implement it: :class:`ModelPlant` (our compiled model, fixed-step RK4: the
same arithmetic as the compiled loop, which is its fast path), :class:`ScipyPlant` (our model
integrated by DOP853, the reference integrator) and
:class:`prr_experiments.sim.mujoco.plant.MujocoPlant` (the same mechanism built in MuJoCo). Each
takes the run's :class:`~prr_experiments.sim.records.PayloadSchedule`.
:func:`run_stepped_loop` runs any of them through the same compiled
:func:`~prr_experiments.sim.loop.control_sample` as the compiled loop.
"""

from __future__ import annotations

from typing import Protocol

import numba
import numpy as np

from prr_experiments.control.records import ControlStatus
from prr_experiments.robot.kinematics import STATUS_OK
from prr_experiments.sim.interrupts import raise_if_interrupted
from prr_experiments.sim.loop import control_sample, joint_state_into, theta_at
from prr_experiments.sim.plant_dynamics import (
    STATE_SIZE,
    command_motors,
    new_plant_work,
    rates_at_into,
    rk4_period_into,
)
from prr_experiments.sim.records import LoopOutcome, PlantDetail, PlantModel, RunStatus


class Plant(Protocol):
    """What the stepped loop needs of a plant."""

    def platform_state(self) -> np.ndarray:
        """``(X, X_dot)`` now, shape (6,)."""

    def joint_state(self) -> np.ndarray:
        """The true ``(q, q_dot)`` now, shape (6,): what the sensors measure."""

    def advance(self, k: int, start: np.ndarray, target: np.ndarray) -> bool:
        """Integrate over the period from sample ``k`` with the motors' slider forces going
        from ``start`` toward ``target`` (N; equal without actuator lag); False if the plant
        left the reachable workspace."""


class ModelPlant:
    """Our compiled model, ``substeps`` fixed RK4 steps per period."""

    def __init__(self, model: PlantModel, initial_state, period: float, substeps: int):
        self.model, self.period, self.substeps = model, period, substeps
        self.state = np.zeros(STATE_SIZE)
        self.state[: len(initial_state)] = initial_state
        self._work = new_plant_work()
        self._joints = np.empty(6)

    def platform_state(self) -> np.ndarray:
        return self.state

    def joint_state(self) -> np.ndarray:
        joint_state_into(self.model.geometry, self.state, self._joints)
        return self._joints

    def advance(self, k: int, start: np.ndarray, target: np.ndarray) -> bool:
        status = rk4_period_into(
            self.model,
            theta_at(self.model.payload, k),
            k,
            np.ascontiguousarray(start, dtype=float),
            np.ascontiguousarray(target, dtype=float),
            self.state,
            self.period,
            self.substeps,
            self._work,
        )
        return status == STATUS_OK


class _LeftWorkspace(Exception):
    pass


class ScipyPlant(ModelPlant):
    """Our model integrated by DOP853 across each period (the reference integrator)."""

    def __init__(self, model: PlantModel, initial_state, period: float, rtol: float, atol: float):
        super().__init__(model, initial_state, period, 1)
        self.rtol, self.atol = rtol, atol
        self._derivative = np.empty(STATE_SIZE)

    def advance(self, k: int, start: np.ndarray, target: np.ndarray) -> bool:
        theta = theta_at(self.model.payload, k)
        start = np.array(start, dtype=float)
        target = np.array(target, dtype=float)

        def rhs(t, y):
            code = rates_at_into(
                self.model,
                theta,
                np.ascontiguousarray(y),
                start,
                target,
                float(t),
                k,
                self._work,
                self._derivative,
            )
            if code != STATUS_OK:
                raise _LeftWorkspace
            return self._derivative.copy()

        # Imported here: scipy.integrate is 0.3 s of every process's start, used only here.
        from scipy.integrate import solve_ivp

        try:
            solution = solve_ivp(
                rhs, (0.0, self.period), self.state, method="DOP853", rtol=self.rtol, atol=self.atol
            )
        except _LeftWorkspace:
            return False
        self.state = np.ascontiguousarray(solution.y[:, -1])
        return True


def run_stepped_loop(
    plant: Plant, plant_model: PlantModel, sensor, params, state, references, log
) -> LoopOutcome:
    """The loop of :func:`prr_experiments.sim.loop.run_closed_loop`, for any :class:`Plant`.

    ``plant_model`` supplies the health checks (geometry and limits) of the platform state.
    """
    n = references.pose.shape[0]
    sample = command = None
    actuator = plant_model.actuator
    motor = np.zeros(3)
    target = np.empty(3)
    padded = np.zeros(STATE_SIZE)  # plants without bristle states (MuJoCo) give (X, X_dot)
    for k in range(n):
        raise_if_interrupted()  # a Ctrl-C waits for the end of a sample, never longer
        platform = plant.platform_state()
        padded[: len(platform)] = platform
        arguments = (
            k,
            plant_model,
            padded,
            np.ascontiguousarray(plant.joint_state(), dtype=float),
            sensor,
            params,
            state,
            references,
            log,
        )
        if sample is None:
            # The compiled sample for these argument types, resolved once: numba's dispatch
            # would type the records again at every call (half the cost of a sample).
            sample = control_sample.compile(tuple(numba.typeof(a) for a in arguments))
        status, detail, control, leg = sample(*arguments)
        if status != RunStatus.COMPLETED:
            return LoopOutcome(status, k, detail, control, leg)
        if command is None:
            command = command_motors.compile(
                tuple(numba.typeof(a) for a in (actuator, log, k, params.period, motor, target))
            )
        command(actuator, log, k, params.period, motor, target)
        if k == n - 1:
            break
        if not plant.advance(k, motor, target):
            return LoopOutcome(
                RunStatus.LEFT_WORKSPACE, k + 1, PlantDetail.UNREACHABLE, ControlStatus.OK, -1
            )
    return LoopOutcome(RunStatus.COMPLETED, n, PlantDetail.NONE, ControlStatus.OK, -1)
