"""The compiled sampled-data closed loop (SPEC 6).

At each sample ``t_k = k dt``: check the plant's state (run statuses), measure (sensor model),
run the controller (:func:`~prr_experiments.control.core.controller_step`, which sees only the
reference and the measurements), log, then integrate the plant over one period with the torque
held (zero-order hold) by ``substeps`` fixed RK4 steps. :func:`control_sample` is shared with
the adaptive-solver reference loop of :mod:`prr_experiments.sim.reference`.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.core import controller_step
from prr_experiments.control.layout import (
    CONTROL_FK_FAILED,
    CONTROL_OK,
    O_FORCE,
    P_DT,
    S_GAIN,
    S_THETA,
)
from prr_experiments.robot.dynamics import new_state_buffers, plant_derivative_into
from prr_experiments.robot.kinematics import (
    STATUS_OK,
    inverse_kinematics_into,
    jacobian_into,
    leg_terms_into,
    platform_conditioning,
)

RUN_COMPLETED = 0
RUN_DIVERGED = 1
RUN_LEFT_WORKSPACE = 2
RUN_SINGULAR = 3
RUN_FK_FAILED = 4
RUN_CONTROLLER_FAILED = 5

#: Detail codes returned beside a run status (what exactly happened).
DETAIL_NONE = 0
DETAIL_NOT_FINITE = 1
DETAIL_TOO_FAST = 2
DETAIL_UNREACHABLE = 3
DETAIL_STROKE = 4
DETAIL_GUIDE = 5
DETAIL_PLATFORM = 6

# Layout of the plant limits vector.
LIMIT_PLATFORM_RADIUS, LIMIT_GUIDE, LIMIT_PLATFORM, LIMIT_SPEED = range(4)


@jit
def plant_status(geom, link_length, limits, strokes, plant_state):
    """Run status of a plant state: ``(status, detail, leg)``; ``RUN_COMPLETED`` if healthy."""
    for k in range(6):
        if not math.isfinite(plant_state[k]):
            return RUN_DIVERGED, DETAIL_NOT_FINITE, -1
    speed = max(
        abs(plant_state[3]),
        abs(plant_state[4]),
        abs(plant_state[5]) * limits[LIMIT_PLATFORM_RADIUS],
    )
    if speed > limits[LIMIT_SPEED]:
        return RUN_DIVERGED, DETAIL_TOO_FAST, -1
    q = np.empty(3)
    status, leg = inverse_kinematics_into(geom, link_length, plant_state[:3], q)
    if status != STATUS_OK:
        return RUN_LEFT_WORKSPACE, DETAIL_UNREACHABLE, leg
    for leg in range(3):
        if q[leg] < strokes[leg, 0] or q[leg] > strokes[leg, 1]:
            return RUN_LEFT_WORKSPACE, DETAIL_STROKE, leg
    link_vectors = np.empty((3, 2))
    offsets = np.empty((3, 2))
    rows = np.empty((3, 3))
    deltas = np.empty(3)
    leg_terms_into(geom, plant_state[:3], q, link_vectors, offsets, rows, deltas)
    for leg in range(3):
        if abs(deltas[leg]) / link_length < limits[LIMIT_GUIDE]:
            return RUN_SINGULAR, DETAIL_GUIDE, leg
    conditioning = platform_conditioning(rows, link_length, limits[LIMIT_PLATFORM_RADIUS])
    if conditioning < limits[LIMIT_PLATFORM]:
        return RUN_SINGULAR, DETAIL_PLATFORM, -1
    return RUN_COMPLETED, DETAIL_NONE, -1


@jit
def sensor_into(sensor, q_true, q_dot_true, noise_row, previous_q, first, dt, out):
    """Sensor model: ``out[:3]`` measured ``q``, ``out[3:6]`` measured ``q_dot``.

    ``sensor = (resolution, difference)``: positions quantized to ``resolution`` metres (0 for
    none) after adding ``noise_row[:3]``; velocity by backward difference of the measured
    positions if ``difference`` is 1 (zero at the first sample), else ``q_dot_true`` plus
    ``noise_row[3:]``.
    """
    resolution = sensor[0]
    for leg in range(3):
        value = q_true[leg] + noise_row[leg]
        if resolution > 0.0:
            value = resolution * np.round(value / resolution)
        out[leg] = value
        if sensor[1] != 0.0:
            out[3 + leg] = 0.0 if first else (value - previous_q[leg]) / dt
        else:
            out[3 + leg] = q_dot_true[leg] + noise_row[3 + leg]


@jit
def joint_state_into(geom, link_length, plant_state, out):
    """The true slider state of a platform-coordinate plant: ``out = (q, q_dot)`` (6,)."""
    q_true = out[:3]
    inverse_kinematics_into(geom, link_length, plant_state[:3], q_true)
    jac = np.empty((3, 3))
    jacobian_into(geom, link_length, plant_state[:3], q_true, jac)
    out[3:6] = jac @ plant_state[3:6]


@jit
def control_sample(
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
):
    """Everything that happens at sample ``k``: check the plant, measure, control, log.

    ``plant_state`` is the platform state (for the health checks and the log) and
    ``joint_state`` the plant's true ``(q, q_dot)``, which the sensor model measures (from our
    inverse kinematics, or from another plant's own joints). Returns ``(status, detail, leg)``;
    the logs' row ``k`` is complete only on success.
    """
    status, detail, leg = plant_status(plant_geom, plant_length, limits, strokes, plant_state)
    if status != RUN_COMPLETED:
        return status, detail, leg
    dt = params[P_DT]
    log_plant[k, :] = plant_state
    previous = log_sensor[k - 1, :3] if k > 0 else log_sensor[0, :3]
    sensor_into(
        sensor, joint_state[:3], joint_state[3:6], noise[k], previous, k == 0, dt, log_sensor[k]
    )
    log_sensor[k, 6:9] = joint_state[:3]
    control = controller_step(
        control_geom,
        control_length,
        params,
        state,
        references[k],
        log_sensor[k, :3],
        log_sensor[k, 3:6],
        log_output[k],
    )
    if control != CONTROL_OK:
        return (
            (RUN_FK_FAILED if control == CONTROL_FK_FAILED else RUN_CONTROLLER_FAILED),
            control,
            -1,
        )
    for j in range(6):
        log_theta[k, j] = state[S_THETA + j]
        log_gain[k, j] = state[S_GAIN + 7 * j]
    return RUN_COMPLETED, DETAIL_NONE, -1


@jit
def rk4_period_into(geom, link_length, theta, force, plant_state, period, substeps, buffers):
    """Advance ``plant_state`` (6,) over ``period`` with ``force`` held, by fixed-step RK4.

    Returns ``STATUS_OK`` or the kinematics status of a stage that left the reachable set.
    """
    h = period / substeps
    scratch = np.empty((4, 3, 3))
    k1 = np.empty(6)
    k2 = np.empty(6)
    k3 = np.empty(6)
    k4 = np.empty(6)
    stage = np.empty(6)
    for _ in range(substeps):
        status = plant_derivative_into(
            geom, link_length, theta, plant_state, force, buffers, scratch, k1
        )
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + 0.5 * h * k1[j]
        status = plant_derivative_into(geom, link_length, theta, stage, force, buffers, scratch, k2)
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + 0.5 * h * k2[j]
        status = plant_derivative_into(geom, link_length, theta, stage, force, buffers, scratch, k3)
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + h * k3[j]
        status = plant_derivative_into(geom, link_length, theta, stage, force, buffers, scratch, k4)
        if status != STATUS_OK:
            return status
        for j in range(6):
            plant_state[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return STATUS_OK


@jit
def run_closed_loop(
    plant_geom,
    plant_length,
    limits,
    strokes,
    theta_before,
    theta_after,
    step_index,
    initial_state,
    substeps,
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
):
    """The whole fixed-step run. Returns ``(status, samples_done, detail, leg)``.

    The true parameters are ``theta_before`` for periods starting before sample
    ``step_index`` and ``theta_after`` from then on (a payload step at a sample instant).
    """
    n = references.shape[0]
    period = params[P_DT]
    plant_state = initial_state.copy()
    joint_state = np.empty(6)
    buffers = new_state_buffers()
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
        force = log_output[k, O_FORCE : O_FORCE + 3]
        kinematic = rk4_period_into(
            plant_geom, plant_length, theta, force, plant_state, period, substeps, buffers
        )
        if kinematic != STATUS_OK:
            return RUN_LEFT_WORKSPACE, k + 1, DETAIL_UNREACHABLE, -1
    return RUN_COMPLETED, n, DETAIL_NONE, -1


@jit
def first_bad_pose(geom, link_length, limits, strokes, poses):
    """Index of the first pose (rows of ``poses``, (n, 3)) that is unusable, with its status,
    detail and leg; ``(-1, RUN_COMPLETED, DETAIL_NONE, -1)`` if all are fine."""
    state = np.zeros(6)
    for k in range(poses.shape[0]):
        state[:3] = poses[k]
        status, detail, leg = plant_status(geom, link_length, limits, strokes, state)
        if status != RUN_COMPLETED:
            return k, status, detail, leg
    return -1, RUN_COMPLETED, DETAIL_NONE, -1
