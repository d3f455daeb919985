"""The compiled controller step: PD, and adaptive synchronization (A-S) with its estimator.

One function, :func:`controller_step`, serves every controller: it reads only the time-free
reference ``(X_d, X_d_dot, X_d_ddot)``, the measured ``q`` and ``q_dot``, and the controller's
own ``params`` and ``state`` (layouts in :mod:`prr_experiments.control.layout`). It has no
access to the plant: where it needs the pose it solves its own forward kinematics on the
measured ``q``. Equations and every deviation from the paper: ``docs/controllers.md``.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.layout import (
    ACCEL_FILTERED_DIFFERENCE,
    CONTROL_FK_FAILED,
    CONTROL_OK,
    CONTROL_REFERENCE_UNREACHABLE,
    CONTROL_SINGULAR,
    ESTIMATOR_COMPOSITE,
    ESTIMATOR_NONE,
    ESTIMATOR_ORACLE,
    KIND_PD,
    O_COUPLED,
    O_FORCE,
    O_POSE_ESTIMATE,
    O_PREDICTION,
    O_Q_DESIRED,
    O_Q_DOT_DESIRED,
    O_SLIDING,
    O_SYNC,
    O_TORQUE,
    O_TRACKING,
    P_ACCEL_ESTIMATE,
    P_ACCEL_FILTER_RATE,
    P_DT,
    P_ESTIMATE_MASK,
    P_ESTIMATOR,
    P_FEEDFORWARD,
    P_FILTER_RATE,
    P_FK_TOLERANCE,
    P_FORGETTING,
    P_GAIN_A,
    P_GAIN_B,
    P_GAIN_BOUND,
    P_GAMMA,
    P_KIND,
    P_LAMBDA,
    P_P_INITIAL,
    P_RATIO,
    P_SYNC_GAIN,
    P_THETA_NOMINAL,
    P_THETA_TRUE,
    P_TORQUE_LIMIT,
    P_VARIANT,
    S_ACCEL_ESTIMATE,
    S_APPLIED_FORCE,
    S_F_FORCE,
    S_F_FRICTION,
    S_F_MOMENTUM,
    S_F_TRANSPOSE,
    S_GAIN,
    S_NORM_VECTOR,
    S_POSE,
    S_PREV_FRICTION,
    S_PREV_MOMENTUM,
    S_PREV_TRANSPOSE,
    S_PREVIOUS_Q_DOT,
    S_STEPS,
    S_SYNC_INTEGRAL,
    S_THETA,
    VARIANT_LYAPUNOV,
)
from prr_experiments.robot.dynamics import (
    N_PARAMETERS,
    new_state_buffers,
    prediction_regressors_into,
    regressor_into,
    slider_force_into,
    state_terms_into,
)
from prr_experiments.robot.kinematics import (
    STATUS_OK,
    forward_kinematics_into,
    inverse3_into,
    jacobian_into,
)

FK_MAX_ITERATIONS = 50


@jit
def reset_state(params, state):
    """Initial controller state: ``theta_hat = theta_nominal``, ``P = P(0)``, filters at rest.

    ``state[S_POSE:S_POSE + 3]`` (the forward-kinematics warm start) must be set by the caller
    to a pose near the robot's initial one (a real controller knows its homing pose).
    """
    pose = state[S_POSE : S_POSE + 3].copy()
    state[:] = 0.0
    state[S_POSE : S_POSE + 3] = pose
    for k in range(N_PARAMETERS):
        state[S_THETA + k] = params[P_THETA_NOMINAL + k]
        state[S_GAIN + 7 * k] = params[P_P_INITIAL + k] * params[P_ESTIMATE_MASK + k]
        state[S_NORM_VECTOR + k] = 1.0 / math.sqrt(N_PARAMETERS)


@jit
def _spectral_norm(gain, vector):
    """``||P||_2`` of the symmetric PSD ``P`` by power iteration warm-started from ``vector``.

    ``P`` changes little between samples, so two iterations from the last vector track the
    dominant eigenvalue; the Rayleigh quotient is returned and ``vector`` updated in place.
    """
    product = np.empty(N_PARAMETERS)
    for _ in range(2):
        size = 0.0
        for r in range(N_PARAMETERS):
            total = 0.0
            for c in range(N_PARAMETERS):
                total += gain[r, c] * vector[c]
            product[r] = total
            size += total * total
        size = math.sqrt(size)
        if size == 0.0:
            return 0.0
        for r in range(N_PARAMETERS):
            vector[r] = product[r] / size
    norm = 0.0
    for r in range(N_PARAMETERS):
        for c in range(N_PARAMETERS):
            norm += vector[r] * gain[r, c] * vector[c]
    return norm


@jit
def _update_gain_matrix(gain, prediction_regressor, forgetting_rate, dt):
    """One exact step of ``d(P^-1)/dt = -lambda P^-1 + W^T W`` (Euler in ``P^-1``).

    ``P^-1 <- (1 - lambda dt) P^-1 + dt W^T W``, written with the matrix-inversion lemma so
    only a 3x3 system is solved:
    ``P <- [P - P W^T (((1 - lambda dt)/dt) I + W P W^T)^-1 W P] / (1 - lambda dt)``.
    ``P`` stays symmetric positive semi-definite for any ``dt`` (no step-size limit), and the
    directions with ``P = 0`` (parameters not estimated) stay zero.
    """
    keep = 1.0 - forgetting_rate * dt
    pw = gain @ prediction_regressor.T  # (6, 3)
    inner = prediction_regressor @ pw  # (3, 3)
    for r in range(3):
        inner[r, r] += keep / dt
    inner_inv = np.empty((3, 3))
    if inverse3_into(inner, inner_inv) == 0.0:
        return
    correction = pw @ inner_inv @ pw.T
    for r in range(N_PARAMETERS):
        for c in range(N_PARAMETERS):
            gain[r, c] = (gain[r, c] - correction[r, c]) / keep
    # Symmetrize against rounding.
    for r in range(N_PARAMETERS):
        for c in range(r + 1, N_PARAMETERS):
            mean = 0.5 * (gain[r, c] + gain[c, r])
            gain[r, c] = mean
            gain[c, r] = mean


@jit
def _filter_block(state, filtered_at, previous_at, current, alpha):
    """First-order filter ``lambda_f / (p + lambda_f)`` of a (3, 6) signal, exact for a
    linear-in-time input (trapezoidal average of the last two samples)."""
    for r in range(3):
        for c in range(N_PARAMETERS):
            index = r * N_PARAMETERS + c
            average = 0.5 * (state[previous_at + index] + current[r, c])
            state[filtered_at + index] = (
                alpha * state[filtered_at + index] + (1.0 - alpha) * average
            )
            state[previous_at + index] = current[r, c]


@jit
def _estimator_update(params, state, buffers, pose_rate, regressor, sliding, out):
    """Bounded-gain-forgetting composite adaptation (SPEC 5.3), one sample."""
    mode = int(params[P_ESTIMATOR])
    dt = params[P_DT]
    theta_hat = state[S_THETA : S_THETA + N_PARAMETERS]
    gain = state[S_GAIN : S_GAIN + N_PARAMETERS * N_PARAMETERS].reshape(
        (N_PARAMETERS, N_PARAMETERS)
    )
    filter_rate = params[P_FILTER_RATE]
    alpha = math.exp(-filter_rate * dt)
    momentum = np.empty((3, N_PARAMETERS))
    transpose = np.empty((3, N_PARAMETERS))
    friction = np.empty((3, N_PARAMETERS))
    prediction_regressors_into(buffers, pose_rate, momentum, transpose, friction)
    if state[S_STEPS] == 0.0:
        # At the first sample the trapezoidal inputs start from the current value.
        for r in range(3):
            for c in range(N_PARAMETERS):
                index = r * N_PARAMETERS + c
                state[S_PREV_MOMENTUM + index] = momentum[r, c]
                state[S_PREV_TRANSPOSE + index] = transpose[r, c]
                state[S_PREV_FRICTION + index] = friction[r, c]
    _filter_block(state, S_F_MOMENTUM, S_PREV_MOMENTUM, momentum, alpha)
    _filter_block(state, S_F_TRANSPOSE, S_PREV_TRANSPOSE, transpose, alpha)
    _filter_block(state, S_F_FRICTION, S_PREV_FRICTION, friction, alpha)
    # The force was held over the last period, so its filter update is exact.
    for r in range(3):
        state[S_F_FORCE + r] = (
            alpha * state[S_F_FORCE + r] + (1.0 - alpha) * state[S_APPLIED_FORCE + r]
        )
    # W theta = F[F_a] for the true theta (no acceleration needed).
    prediction = np.empty((3, N_PARAMETERS))
    for r in range(3):
        for c in range(N_PARAMETERS):
            index = r * N_PARAMETERS + c
            prediction[r, c] = (
                filter_rate * (momentum[r, c] - state[S_F_MOMENTUM + index])
                - state[S_F_TRANSPOSE + index]
                + state[S_F_FRICTION + index]
            )
    prediction_error = np.zeros(3)
    if mode == ESTIMATOR_COMPOSITE:
        prediction_error = prediction @ theta_hat
        for r in range(3):
            prediction_error[r] -= state[S_F_FORCE + r]
    elif mode == ESTIMATOR_ORACLE:
        # Simulation only: the true parameters are known here and nowhere else.
        error = theta_hat - params[P_THETA_TRUE : P_THETA_TRUE + N_PARAMETERS]
        prediction_error = prediction @ error
    for r in range(3):
        out[O_PREDICTION + r] = prediction_error[r]
    if mode == ESTIMATOR_COMPOSITE or mode == ESTIMATOR_ORACLE:
        norm = _spectral_norm(gain, state[S_NORM_VECTOR : S_NORM_VECTOR + N_PARAMETERS])
        forgetting_rate = params[P_FORGETTING] * (1.0 - norm / params[P_GAIN_BOUND])
        _update_gain_matrix(gain, prediction, forgetting_rate, dt)
    # theta_hat_dot = -P (Y^T r + W^T e_1); P is zero on the parameters not estimated.
    drive = regressor.T @ sliding + prediction.T @ prediction_error
    step = gain @ drive
    for k in range(N_PARAMETERS):
        theta_hat[k] -= dt * step[k] * params[P_ESTIMATE_MASK + k]


@jit
def _filtered_acceleration(params, state, q_dot):
    """``q_ddot`` estimate: backward difference of the measured velocity through a first-order
    filter of rate ``accel_filter_rate`` (zero at the first sample, which is at rest)."""
    dt = params[P_DT]
    alpha = math.exp(-params[P_ACCEL_FILTER_RATE] * dt)
    estimate = np.empty(3)
    for leg in range(3):
        raw = 0.0 if state[S_STEPS] == 0.0 else (q_dot[leg] - state[S_PREVIOUS_Q_DOT + leg]) / dt
        value = alpha * state[S_ACCEL_ESTIMATE + leg] + (1.0 - alpha) * raw
        state[S_ACCEL_ESTIMATE + leg] = value
        state[S_PREVIOUS_Q_DOT + leg] = q_dot[leg]
        estimate[leg] = value
    return estimate


@jit
def controller_step(geom, link_length, params, state, reference, q, q_dot, out):
    """One sample of the controller: measurements in, motor torques out.

    Parameters
    ----------
    geom, link_length
        The controller's model of the geometry (packed, see ``RobotGeometry.packed``).
    params, state : ndarray
        Settings and state vectors (layouts: :mod:`prr_experiments.control.layout`).
    reference : ndarray, shape (9,)
        ``X_d, X_d_dot, X_d_ddot`` at this sample (m, rad and their rates).
    q, q_dot : ndarray, shape (3,)
        Measured slider positions (m) and velocities (m/s).
    out : ndarray, shape (OUTPUT_SIZE,)
        Torques and diagnostic signals of this sample (``O_*`` blocks).

    Returns
    -------
    int
        ``CONTROL_OK`` or the reason the step could not be computed.
    """
    pose_d = reference[0:3]
    rate_d = reference[3:6]
    accel_d = reference[6:9]
    desired = new_state_buffers()
    status, _, _ = state_terms_into(geom, link_length, pose_d, rate_d, desired)
    if status != STATUS_OK:
        return CONTROL_REFERENCE_UNREACHABLE
    q_d = desired[0]
    jac_d = desired[1]
    q_d_dot = jac_d @ rate_d
    q_d_ddot = jac_d @ accel_d + desired[2] @ rate_d

    pose = np.empty(3)
    fk_status, _ = forward_kinematics_into(
        geom,
        link_length,
        q,
        state[S_POSE : S_POSE + 3],
        pose,
        params[P_FK_TOLERANCE],
        FK_MAX_ITERATIONS,
    )
    if fk_status != STATUS_OK:
        return CONTROL_FK_FAILED
    state[S_POSE : S_POSE + 3] = pose
    jac = np.empty((3, 3))
    jac_inv = np.empty((3, 3))
    if jacobian_into(geom, link_length, pose, q, jac) == 0.0 or inverse3_into(jac, jac_inv) == 0.0:
        return CONTROL_SINGULAR
    pose_rate = jac_inv @ q_dot
    measured = new_state_buffers()
    state_terms_into(geom, link_length, pose, pose_rate, measured)
    jac_rate = measured[2]

    tracking = q - q_d
    tracking_rate = q_dot - q_d_dot
    sync_gain = params[P_SYNC_GAIN : P_SYNC_GAIN + 3]
    # eps = K_C (e_dot + J_P (J_P^-1 - J_Pd^-1) q_d_dot) = K_C (q_dot - J_P(q) X_d_dot)  (eq. 8)
    synchronization = sync_gain * (q_dot - jac @ rate_d)
    force = np.empty(3)
    coupled = tracking.copy()
    sliding = np.zeros(3)
    regressor = np.zeros((3, N_PARAMETERS))
    kind = int(params[P_KIND])
    if kind == KIND_PD:
        force[:] = (
            -params[P_GAIN_A : P_GAIN_A + 3] * tracking
            - params[P_GAIN_B : P_GAIN_B + 3] * tracking_rate
        )
        if params[P_FEEDFORWARD] != 0.0:
            feedforward = np.empty(3)
            slider_force_into(
                desired,
                params[P_THETA_NOMINAL : P_THETA_NOMINAL + N_PARAMETERS],
                rate_d,
                accel_d,
                feedforward,
            )
            force += feedforward
    else:
        gamma = params[P_GAMMA : P_GAMMA + 3]
        lam = params[P_LAMBDA : P_LAMBDA + 3]
        if int(params[P_VARIANT]) == VARIANT_LYAPUNOV:
            # e* = e + Gamma sigma with sigma the integral of eps; the reference velocity
            # u = (I + K_B)^-1 (q_d_dot + K_B J_P X_d_dot - Lambda e*), K_B = Gamma K_C, needs
            # only q, so r = q_dot - u satisfies (I + K_B) r = e*_dot + Lambda e* exactly and
            # u_dot needs no acceleration (docs/controllers.md).
            sigma = state[S_SYNC_INTEGRAL : S_SYNC_INTEGRAL + 3]
            if state[S_STEPS] == 0.0:
                # sigma integrates eps = K_C (e_dot + ...): start it at K_C e so that an initial
                # error is not frozen into e* (with a resting reference sigma = K_C e exactly).
                for leg in range(3):
                    sigma[leg] = sync_gain[leg] * tracking[leg]
            coupled = tracking + gamma * sigma
            coupling = gamma * sync_gain
            ref_rate = (q_d_dot + coupling * (jac @ rate_d) - lam * coupled) / (1.0 + coupling)
            sliding = q_dot - ref_rate
            coupled_rate = tracking_rate + gamma * synchronization
            ref_accel = (
                q_d_ddot + coupling * (jac_rate @ rate_d + jac @ accel_d) - lam * coupled_rate
            ) / (1.0 + coupling)
            for leg in range(3):
                sigma[leg] += params[P_DT] * synchronization[leg]
        else:
            coupled = tracking + gamma * synchronization  # e* (eq. 10)
            ref_rate = q_d_dot - gamma * tracking_rate - lam * coupled  # u (eq. 11)
            sliding = q_dot - ref_rate  # r (eq. 12, first line)
            # u_dot needs q_ddot, which no sensor gives (SPEC 5.2). Default: q_ddot replaced by
            # q_d_ddot, so e_ddot = 0 and eps_dot = K_C (q_d_ddot - J_P_dot X_d_dot - J_P X_d_ddot).
            accel = q_d_ddot
            if int(params[P_ACCEL_ESTIMATE]) == ACCEL_FILTERED_DIFFERENCE:
                accel = _filtered_acceleration(params, state, q_dot)
            sync_rate = sync_gain * (accel - jac_rate @ rate_d - jac @ accel_d)
            coupled_rate = tracking_rate + gamma * sync_rate
            ref_accel = q_d_ddot - gamma * (accel - q_d_ddot) - lam * coupled_rate
        regressor_into(measured, ref_rate, ref_accel, regressor)
        theta_hat = state[S_THETA : S_THETA + N_PARAMETERS]
        force[:] = (
            regressor @ theta_hat
            - params[P_GAIN_A : P_GAIN_A + 3] * sliding
            - params[P_GAIN_B : P_GAIN_B + 3] * coupled
        )  # eq. 15

    ratio = params[P_RATIO]
    for leg in range(3):
        limit = params[P_TORQUE_LIMIT + leg]
        torque = min(max(force[leg] / ratio, -limit), limit)
        force[leg] = torque * ratio
        out[O_TORQUE + leg] = torque
        out[O_FORCE + leg] = force[leg]
        out[O_Q_DESIRED + leg] = q_d[leg]
        out[O_Q_DOT_DESIRED + leg] = q_d_dot[leg]
        out[O_TRACKING + leg] = tracking[leg]
        out[O_SYNC + leg] = synchronization[leg]
        out[O_COUPLED + leg] = coupled[leg]
        out[O_SLIDING + leg] = sliding[leg]
        out[O_POSE_ESTIMATE + leg] = pose[leg]
        out[O_PREDICTION + leg] = 0.0

    if kind != KIND_PD and int(params[P_ESTIMATOR]) != ESTIMATOR_NONE:
        _estimator_update(params, state, measured, pose_rate, regressor, sliding, out)
    for leg in range(3):
        state[S_APPLIED_FORCE + leg] = force[leg]
    state[S_STEPS] += 1.0
    return CONTROL_OK
