"""Adaptive-step reference loop: the same samples and controller, the plant by ``solve_ivp``.

Slow (Python per period) and meant for checking the fixed-step RK4 loop, not for sweeps.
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


def run_reference_loop(
    plant_geom,
    plant_length,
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
    period,
    rtol,
    atol,
):
    """Same contract as :func:`prr_experiments.sim.loop.run_closed_loop` (``logs`` is the
    tuple of its five log arrays); the plant is integrated by DOP853 across each period."""
    log_plant, log_sensor, log_output, log_theta, log_gain = logs
    n = references.shape[0]
    plant_state = initial_state.copy()
    buffers = new_state_buffers()
    scratch = np.empty((4, 3, 3))
    derivative = np.empty(6)
    joint_state = np.empty(6)
    for k in range(n):
        joint_state_into(plant_geom, plant_length, plant_state, joint_state)
        status, detail, leg = control_sample(
            k,
            plant_geom,
            plant_length,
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
            log_plant,
            log_sensor,
            log_output,
            log_theta,
            log_gain,
        )
        if status != RUN_COMPLETED:
            return status, k, detail, leg
        if k == n - 1:
            break
        theta = theta_after if k >= step_index else theta_before
        force = log_output[k, O_FORCE : O_FORCE + 3].copy()

        def rhs(_t, y, theta=theta, force=force):
            y = np.ascontiguousarray(y)
            code = plant_derivative_into(
                plant_geom, plant_length, theta, y, force, buffers, scratch, derivative
            )
            if code != STATUS_OK:
                raise _LeftWorkspace
            return derivative.copy()

        try:
            solution = solve_ivp(
                rhs, (0.0, period), plant_state, method="DOP853", rtol=rtol, atol=atol
            )
        except _LeftWorkspace:
            return RUN_LEFT_WORKSPACE, k + 1, DETAIL_UNREACHABLE, -1
        plant_state = np.ascontiguousarray(solution.y[:, -1])
    return RUN_COMPLETED, n, DETAIL_NONE, -1
