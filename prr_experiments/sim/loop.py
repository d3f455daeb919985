"""The compiled sampled-data closed loop (SPEC 6).

At each sample ``t_k = k T``: check the plant's state (run statuses), measure (sensor model),
run the controller (:func:`~prr_experiments.control.step.controller_step`, which sees only the
reference and the measurements), log, then integrate the plant over one period with the force
held (zero-order hold) by ``substeps`` fixed RK4 steps. :func:`control_sample` is shared with
the Python-stepped loop of :mod:`prr_experiments.sim.stepped_plants` (scipy and MuJoCo plants).
"""

from __future__ import annotations

import math

import numpy as np
from numba import prange

from prr_experiments._jit import jit
from prr_experiments.control.filters import backward_difference, low_pass
from prr_experiments.control.records import ControlSignals, ControlStatus, ReferenceSample
from prr_experiments.control.step import controller_step
from prr_experiments.robot.kinematics import (
    STATUS_OK,
    inverse_kinematics_into,
    jacobian_into,
    leg_terms_into,
    platform_conditioning,
)
from prr_experiments.robot.linalg import mat_vec
from prr_experiments.sim.plant_dynamics import (
    command_motors,
    friction_into,
    new_plant_work,
    rk4_period_into,
)
from prr_experiments.sim.records import LoopOutcome, PlantDetail, RunStatus, VelocitySource


@jit
def plant_status(plant, plant_state):
    """Run status of a plant state: ``(status, detail, leg)``; ``COMPLETED`` if healthy."""
    # Fields read once and one return (see rates_at_into: numba's reference counts of the
    # records' arrays are pruned only then; this runs every sample).
    geometry = plant.geometry
    stroke_limits = geometry.stroke_limits
    limits = plant.limits
    status, detail, leg = RunStatus.COMPLETED, PlantDetail.NONE, -1
    for k in range(6):
        if not math.isfinite(plant_state[k]):
            status, detail = RunStatus.DIVERGED, PlantDetail.NOT_FINITE
    if status == RunStatus.COMPLETED:
        speed = max(
            abs(plant_state[3]),
            abs(plant_state[4]),
            abs(plant_state[5]) * geometry.platform_radius,
        )
        if speed > limits.divergence_speed:
            status, detail = RunStatus.DIVERGED, PlantDetail.TOO_FAST
    # One allocation for the work arrays.
    work = np.empty((5, 3))
    if status == RunStatus.COMPLETED:
        kinematics, bad_leg = inverse_kinematics_into(geometry, plant_state[:3], work[0])
        if kinematics != STATUS_OK:
            status, detail, leg = RunStatus.LEFT_WORKSPACE, PlantDetail.UNREACHABLE, bad_leg
    if status == RunStatus.COMPLETED:
        for i in range(3):
            outside = work[0, i] < stroke_limits[i, 0] or work[0, i] > stroke_limits[i, 1]
            if outside and leg < 0:
                status, detail, leg = RunStatus.LEFT_WORKSPACE, PlantDetail.STROKE, i
    if status == RunStatus.COMPLETED:
        leg_terms_into(geometry, plant_state[:3], work[0], work[1:4], work[4])
        for i in range(3):
            near = abs(work[4, i]) / geometry.link_lengths[i] < limits.guide_threshold
            if near and leg < 0:
                status, detail, leg = RunStatus.SINGULAR, PlantDetail.GUIDE, i
    if status == RunStatus.COMPLETED:
        if platform_conditioning(geometry, work[1:4]) < limits.platform_threshold:
            status, detail = RunStatus.SINGULAR, PlantDetail.PLATFORM
    return status, detail, leg


@jit
def measure(sensor, k, period, q_true, q_dot_true, previous_q, previous_q_dot, q_out, q_dot_out):
    """The sensor model at sample ``k``: measured ``q`` into ``q_out``, ``q_dot`` into
    ``q_dot_out``.

    Positions get ``sensor.position_noise[k]`` and are quantized to ``sensor.resolution``
    (0: none). The velocity is the true ``q_dot`` plus ``sensor.velocity_noise[k]``
    (``EXACT``), the backward difference of the measured positions over one ``period``
    (``DIFFERENCE``; zero at the first sample, which is at rest), or that difference through
    the first-order low-pass of rate ``sensor.velocity_filter_rate`` whose last output is
    ``previous_q_dot`` (``FILTERED_DIFFERENCE``).
    """
    resolution = sensor.resolution
    source = sensor.velocity_source
    alpha = math.exp(-sensor.velocity_filter_rate * period)
    for leg in range(3):
        value = q_true[leg] + sensor.position_noise[k, leg]
        if resolution > 0.0:
            value = resolution * np.round(value / resolution)
        q_out[leg] = value
        if source == VelocitySource.EXACT:
            q_dot_out[leg] = q_dot_true[leg] + sensor.velocity_noise[k, leg]
        else:
            raw = backward_difference(value, previous_q[leg], period, k == 0)
            if source == VelocitySource.FILTERED_DIFFERENCE:
                last = 0.0 if k == 0 else previous_q_dot[leg]
                raw = low_pass(last, raw, alpha)
            q_dot_out[leg] = raw


@jit
def joint_state_into(geometry, plant_state, out):
    """The true slider state of a platform-coordinate plant: ``out = (q, q_dot)`` (6,) from
    its ``(X, X_dot, ...)``."""
    q_true = out[:3]
    inverse_kinematics_into(geometry, plant_state[:3], q_true)
    jac = np.empty((3, 3))
    jacobian_into(geometry, plant_state[:3], q_true, jac)
    rate = mat_vec(jac, plant_state[3:6])
    for leg in range(3):
        out[3 + leg] = rate[leg]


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

    ``plant_state`` is the plant's ``(X, X_dot, z)`` (for the health checks and the log) and
    ``joint_state`` its true ``(q, q_dot)``, which the sensor model measures (from our
    inverse kinematics, or from another plant's own joints). Returns ``(status, plant_detail,
    control_status, leg)``; row ``k`` of ``log`` is complete only on success (but for
    ``applied_force``, which the loop writes when it applies the motors' force).
    """
    status, detail, leg = plant_status(plant, plant_state)
    if status != RunStatus.COMPLETED:
        return status, detail, ControlStatus.OK, leg
    for j in range(3):
        log.pose[k, j] = plant_state[j]
        log.pose_rate[k, j] = plant_state[3 + j]
        log.q[k, j] = joint_state[j]
        log.q_dot[k, j] = joint_state[3 + j]
    bristle_rate = np.empty(3)
    friction_into(
        plant.friction, joint_state[3:6], plant_state[6:9], log.friction_force[k], bristle_rate
    )
    previous = log.q_measured[k - 1] if k > 0 else log.q_measured[0]
    previous_rate = log.q_dot_measured[k - 1] if k > 0 else log.q_dot_measured[0]
    measure(
        sensor,
        k,
        params.period,
        joint_state[:3],
        joint_state[3:6],
        previous,
        previous_rate,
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
    for j in range(state.estimator.theta_hat.shape[0]):
        log.theta_hat[k, j] = state.estimator.theta_hat[j]
        log.gain_diagonal[k, j] = state.estimator.adaptation_gain[j, j]
    return RunStatus.COMPLETED, PlantDetail.NONE, ControlStatus.OK, -1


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
    initial_state : ndarray, shape (9,)
        The plant's ``(X, X_dot, z)`` at the first sample (not modified).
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
    work = new_plant_work()
    motor = np.zeros(3)  # the motors' slider force now (at rest before the first sample)
    target = np.empty(3)
    for k in range(n):
        joint_state_into(plant.geometry, plant_state, joint_state)
        status, detail, control, leg = control_sample(
            k, plant, plant_state, joint_state, sensor, params, state, references, log
        )
        if status != RunStatus.COMPLETED:
            return LoopOutcome(status, k, detail, control, leg)
        command_motors(plant.actuator, log, k, period, motor, target)
        if k == n - 1:
            break
        kinematic = rk4_period_into(
            plant,
            theta_at(plant.payload, k),
            k,
            motor,
            target,
            plant_state,
            period,
            substeps,
            work,
        )
        if kinematic != STATUS_OK:
            return LoopOutcome(
                RunStatus.LEFT_WORKSPACE, k + 1, PlantDetail.UNREACHABLE, ControlStatus.OK, -1
            )
    return LoopOutcome(RunStatus.COMPLETED, n, PlantDetail.NONE, ControlStatus.OK, -1)


@jit(inline=True)
def _replicate_into(outcomes, r, plants, sensors, params, states, references, initial_state,
                    substeps, logs):  # fmt: skip
    """Run replicate ``r`` (:func:`run_closed_loop`) and write its outcome into row ``r``."""
    outcome = run_closed_loop(
        plants[r], sensors[r], params[r], states[r], references, initial_state, substeps, logs[r]
    )
    outcomes[r, 0] = outcome.status
    outcomes[r, 1] = outcome.samples
    outcomes[r, 2] = outcome.plant_detail
    outcomes[r, 3] = outcome.control_status
    outcomes[r, 4] = outcome.leg


@jit(parallel=True)
def run_replicates_parallel(
    plants, sensors, params, states, references, initial_state, substeps, logs
):
    """:func:`run_closed_loop` for every replicate (typed lists of their records, one log
    each) in one compiled call, spread over numba's threads (``numba.prange``;
    ``numba.set_num_threads`` sets how many); returns the outcomes as rows of an (R, 5) int
    array. Each replicate has its own state, log and outcome row, so the results equal those
    of one run after another bit for bit."""
    count = len(plants)
    outcomes = np.empty((count, 5), dtype=np.int64)
    for r in prange(count):
        # prange's index is unsigned; typed lists take a signed one.
        _replicate_into(
            outcomes, np.int64(r), plants, sensors, params, states, references, initial_state,
            substeps, logs,
        )  # fmt: skip
    return outcomes


@jit
def first_bad_pose(plant, poses):
    """Index of the first pose (rows of ``poses``, (n, 3)) that is unusable, with its status,
    detail and leg; ``(-1, COMPLETED, NONE, -1)`` if all are fine."""
    state = np.zeros(9)
    for k in range(poses.shape[0]):
        for j in range(3):
            state[j] = poses[k, j]
        status, detail, leg = plant_status(plant, state)
        if status != RunStatus.COMPLETED:
            return k, status, detail, leg
    return -1, RunStatus.COMPLETED, PlantDetail.NONE, -1
