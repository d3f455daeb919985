"""The compiled sampled-data closed loop (SPEC 6).

At each sample ``t_k = k T``: check the plant's state (run statuses), measure (sensor model),
run the controller (:func:`~prr_experiments.control.step.controller_step`, which sees only the
reference and the measurements), log, then integrate the plant over one period with the force
held (zero-order hold) by ``substeps`` fixed RK4 steps. :func:`control_sample` is shared with
the Python-stepped loop of :mod:`prr_experiments.sim.plants` (scipy and MuJoCo plants).
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.records import ControlSignals, ControlStatus, ReferenceSample
from prr_experiments.control.step import controller_step
from prr_experiments.robot.dynamics import new_state_terms, plant_derivative_into
from prr_experiments.robot.kinematics import (
    STATUS_OK,
    inverse_kinematics_into,
    jacobian_into,
    leg_terms_into,
    platform_conditioning,
)
from prr_experiments.sim.records import LoopOutcome, PlantDetail, RunStatus


@jit
def plant_status(plant, plant_state):
    """Run status of a plant state: ``(status, detail, leg)``; ``COMPLETED`` if healthy."""
    geometry = plant.geometry
    for k in range(6):
        if not math.isfinite(plant_state[k]):
            return RunStatus.DIVERGED, PlantDetail.NOT_FINITE, -1
    speed = max(
        abs(plant_state[3]),
        abs(plant_state[4]),
        abs(plant_state[5]) * geometry.platform_radius,
    )
    if speed > plant.limits.divergence_speed:
        return RunStatus.DIVERGED, PlantDetail.TOO_FAST, -1
    q = np.empty(3)
    status, leg = inverse_kinematics_into(geometry, plant_state[:3], q)
    if status != STATUS_OK:
        return RunStatus.LEFT_WORKSPACE, PlantDetail.UNREACHABLE, leg
    for leg in range(3):
        if q[leg] < geometry.stroke_limits[leg, 0] or q[leg] > geometry.stroke_limits[leg, 1]:
            return RunStatus.LEFT_WORKSPACE, PlantDetail.STROKE, leg
    rows = np.empty((3, 3))
    deltas = np.empty(3)
    leg_terms_into(geometry, plant_state[:3], q, rows, deltas)
    for leg in range(3):
        if abs(deltas[leg]) / geometry.link_length < plant.limits.guide_threshold:
            return RunStatus.SINGULAR, PlantDetail.GUIDE, leg
    if platform_conditioning(geometry, rows) < plant.limits.platform_threshold:
        return RunStatus.SINGULAR, PlantDetail.PLATFORM, -1
    return RunStatus.COMPLETED, PlantDetail.NONE, -1


@jit
def measure(sensor, k, period, q_true, q_dot_true, previous_q, q_out, q_dot_out):
    """The sensor model at sample ``k``: measured ``q`` into ``q_out``, ``q_dot`` into
    ``q_dot_out``.

    Positions get ``sensor.position_noise[k]`` and are quantized to ``sensor.resolution``
    (0: none); the velocity is the backward difference of the measured positions over one
    ``period`` if ``sensor.difference_velocity`` (zero at the first sample, which is at rest),
    else the true ``q_dot`` plus ``sensor.velocity_noise[k]``.
    """
    resolution = sensor.resolution
    for leg in range(3):
        value = q_true[leg] + sensor.position_noise[k, leg]
        if resolution > 0.0:
            value = resolution * np.round(value / resolution)
        q_out[leg] = value
        if sensor.difference_velocity:
            q_dot_out[leg] = 0.0 if k == 0 else (value - previous_q[leg]) / period
        else:
            q_dot_out[leg] = q_dot_true[leg] + sensor.velocity_noise[k, leg]


@jit
def joint_state_into(geometry, plant_state, out):
    """The true slider state of a platform-coordinate plant: ``out = (q, q_dot)`` (6,)."""
    q_true = out[:3]
    inverse_kinematics_into(geometry, plant_state[:3], q_true)
    jac = np.empty((3, 3))
    jacobian_into(geometry, plant_state[:3], q_true, jac)
    out[3:6] = jac @ plant_state[3:6]


@jit
def signals_at(log, k):
    """Row ``k`` of the logged signals, as views (the controller writes straight into them)."""
    s = log.signals
    return ControlSignals(
        s.torque[k],
        s.force[k],
        s.q_desired[k],
        s.q_dot_desired[k],
        s.tracking_error[k],
        s.synchronization_error[k],
        s.coupled_error[k],
        s.sliding_variable[k],
        s.pose_estimate[k],
        s.prediction_error[k],
    )


@jit
def theta_at(payload, k):
    """The plant's true parameters over the period that starts at sample ``k``."""
    return payload.theta_after if k >= payload.step_index else payload.theta_before


@jit
def control_sample(k, plant, plant_state, joint_state, sensor, params, state, references, log):
    """Everything that happens at sample ``k``: check the plant, measure, control, log.

    ``plant_state`` is the platform state (for the health checks and the log) and
    ``joint_state`` the plant's true ``(q, q_dot)``, which the sensor model measures (from our
    inverse kinematics, or from another plant's own joints). Returns ``(status, plant_detail,
    control_status, leg)``; row ``k`` of ``log`` is complete only on success.
    """
    status, detail, leg = plant_status(plant, plant_state)
    if status != RunStatus.COMPLETED:
        return status, detail, ControlStatus.OK, leg
    log.pose[k, :] = plant_state[:3]
    log.pose_rate[k, :] = plant_state[3:6]
    log.q[k, :] = joint_state[:3]
    previous = log.q_measured[k - 1] if k > 0 else log.q_measured[0]
    measure(
        sensor,
        k,
        params.period,
        joint_state[:3],
        joint_state[3:6],
        previous,
        log.q_measured[k],
        log.q_dot_measured[k],
    )
    reference = ReferenceSample(references.pose[k], references.rate[k], references.accel[k])
    control = controller_step(
        params, state, reference, log.q_measured[k], log.q_dot_measured[k], signals_at(log, k)
    )
    if control != ControlStatus.OK:
        failed = (
            RunStatus.FK_FAILED
            if control == ControlStatus.FK_FAILED
            else RunStatus.CONTROLLER_FAILED
        )
        return failed, PlantDetail.NONE, control, -1
    for j in range(6):
        log.theta_hat[k, j] = state.estimator.theta_hat[j]
        log.gain_diagonal[k, j] = state.estimator.gain[j, j]
    return RunStatus.COMPLETED, PlantDetail.NONE, ControlStatus.OK, -1


@jit
def rk4_period_into(geometry, theta, force, plant_state, period, substeps, terms):
    """Advance ``plant_state`` (6,) over ``period`` with ``force`` (N) held, by fixed-step RK4.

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
        status = plant_derivative_into(geometry, theta, plant_state, force, terms, scratch, k1)
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + 0.5 * h * k1[j]
        status = plant_derivative_into(geometry, theta, stage, force, terms, scratch, k2)
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + 0.5 * h * k2[j]
        status = plant_derivative_into(geometry, theta, stage, force, terms, scratch, k3)
        if status != STATUS_OK:
            return status
        for j in range(6):
            stage[j] = plant_state[j] + h * k3[j]
        status = plant_derivative_into(geometry, theta, stage, force, terms, scratch, k4)
        if status != STATUS_OK:
            return status
        for j in range(6):
            plant_state[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return STATUS_OK


@jit
def run_closed_loop(plant, sensor, params, state, references, initial_state, substeps, log):
    """The whole fixed-step run on the compiled plant model.

    Parameters
    ----------
    plant : PlantModel
    sensor : SensorModel
    params : ControllerParams
    state : ControllerState
        A fresh state (updated in place: it is the run's).
    references : References
        ``n`` samples.
    initial_state : ndarray, shape (6,)
        The plant's ``(X, X_dot)`` at the first sample (not modified).
    substeps : int
        RK4 steps per control period.
    log : RunLog
        ``n`` rows, filled.

    Returns
    -------
    LoopOutcome
    """
    n = references.pose.shape[0]
    period = params.period
    plant_state = initial_state.copy()
    joint_state = np.empty(6)
    terms = new_state_terms()
    for k in range(n):
        joint_state_into(plant.geometry, plant_state, joint_state)
        status, detail, control, leg = control_sample(
            k, plant, plant_state, joint_state, sensor, params, state, references, log
        )
        if status != RunStatus.COMPLETED:
            return LoopOutcome(status, k, detail, control, leg)
        if k == n - 1:
            break
        kinematic = rk4_period_into(
            plant.geometry,
            theta_at(plant.payload, k),
            log.signals.force[k],
            plant_state,
            period,
            substeps,
            terms,
        )
        if kinematic != STATUS_OK:
            return LoopOutcome(
                RunStatus.LEFT_WORKSPACE, k + 1, PlantDetail.UNREACHABLE, ControlStatus.OK, -1
            )
    return LoopOutcome(RunStatus.COMPLETED, n, PlantDetail.NONE, ControlStatus.OK, -1)


@jit
def first_bad_pose(plant, poses):
    """Index of the first pose (rows of ``poses``, (n, 3)) that is unusable, with its status,
    detail and leg; ``(-1, COMPLETED, NONE, -1)`` if all are fine."""
    state = np.zeros(6)
    for k in range(poses.shape[0]):
        state[:3] = poses[k]
        status, detail, leg = plant_status(plant, state)
        if status != RunStatus.COMPLETED:
            return k, status, detail, leg
    return -1, RunStatus.COMPLETED, PlantDetail.NONE, -1
