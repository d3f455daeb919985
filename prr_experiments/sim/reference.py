"""Plants advanced from Python, one control period at a time, around the same samples.

:func:`run_stepped_loop` is the loop for plants that cannot live inside the compiled one: the
adaptive-step reference (:class:`ScipyPlant`, ``solve_ivp`` across each period, slow and meant
for checking the fixed-step RK4 loop) and MuJoCo (:mod:`prr_experiments.mujoco.plant`). Every
sample goes through the same compiled :func:`~prr_experiments.sim.loop.control_sample` as the
RK4 loop.
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from prr_experiments.control.layout import O_FORCE
from prr_experiments.robot.dynamics import new_state_buffers, plant_derivative_into
from prr_experiments.robot.kinematics import STATUS_OK
from prr_experiments.sim.loop import (
    DETAIL_NONE,
    DETAIL_UNREACHABLE,
    RUN_COMPLETED,
    RUN_LEFT_WORKSPACE,
    control_sample,
    joint_state_into,
)


class _LeftWorkspace(Exception):
    pass


class ScipyPlant:
    """Our model integrated by DOP853 across each period (the reference integrator)."""

    def __init__(
        self,
        geom,
        link_length,
        theta_before,
        theta_after,
        step_index,
        initial_state,
        period,
        rtol,
        atol,
    ):
        self.geom, self.link_length = geom, link_length
        self.theta_before, self.theta_after, self.step_index = theta_before, theta_after, step_index
        self.state = np.ascontiguousarray(initial_state, dtype=float).copy()
        self.period, self.rtol, self.atol = period, rtol, atol
        self._buffers = new_state_buffers()
        self._scratch = np.empty((4, 3, 3))
        self._derivative = np.empty(6)
        self._joints = np.empty(6)

    def platform_state(self) -> np.ndarray:
        return self.state

    def joint_state(self) -> np.ndarray:
        joint_state_into(self.geom, self.link_length, self.state, self._joints)
        return self._joints

    def advance(self, k: int, output: np.ndarray) -> bool:
        """Hold this sample's force over one period; False if the plant left the workspace."""
        theta = self.theta_after if k >= self.step_index else self.theta_before
        force = output[O_FORCE : O_FORCE + 3].copy()

        def rhs(_t, y):
            code = plant_derivative_into(
                self.geom,
                self.link_length,
                theta,
                np.ascontiguousarray(y),
                force,
                self._buffers,
                self._scratch,
                self._derivative,
            )
            if code != STATUS_OK:
                raise _LeftWorkspace
            return self._derivative.copy()

        try:
            solution = solve_ivp(
                rhs, (0.0, self.period), self.state, method="DOP853", rtol=self.rtol, atol=self.atol
            )
        except _LeftWorkspace:
            return False
        self.state = np.ascontiguousarray(solution.y[:, -1])
        return True


def run_stepped_loop(
    plant,
    plant_geom,
    plant_length,
    limits,
    strokes,
    sensor,
    noise,
    control_geom,
    control_length,
    params,
    state,
    references,
    logs,
):
    """Same contract as :func:`prr_experiments.sim.loop.run_closed_loop` for a ``plant`` with
    ``platform_state()``, ``joint_state()`` (its true ``q, q_dot``) and ``advance(k, output)``."""
    n = references.shape[0]
    log_output = logs[2]
    for k in range(n):
        status, detail, leg = control_sample(
            k,
            plant_geom,
            plant_length,
            limits,
            strokes,
            np.ascontiguousarray(plant.platform_state()),
            np.ascontiguousarray(plant.joint_state()),
            sensor,
            noise,
            control_geom,
            control_length,
            params,
            state,
            references,
            *logs,
        )
        if status != RUN_COMPLETED:
            return status, k, detail, leg
        if k == n - 1:
            break
        if not plant.advance(k, log_output[k]):
            return RUN_LEFT_WORKSPACE, k + 1, DETAIL_UNREACHABLE, -1
    return RUN_COMPLETED, n, DETAIL_NONE, -1
