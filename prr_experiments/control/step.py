"""One sample of any controller, compiled: :func:`controller_step`.

It reads only the reference sample, the measured ``q`` and ``q_dot``, and the controller's own
:class:`~prr_experiments.control.records.ControllerParams` and
:class:`~prr_experiments.control.records.ControllerState`. It has no access to the plant: where
it needs the pose it solves its own forward kinematics on the measured ``q``.
"""

from __future__ import annotations

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.estimation import update_estimate
from prr_experiments.control.laws import (
    desired_joint_motion,
    estimate_pose,
    lyapunov_as_law,
    pd_law,
    printed_as_law,
)
from prr_experiments.control.records import ControlLaw, ControlStatus, EstimatorMode, JointMotion
from prr_experiments.robot.dynamics import (
    friction_regressor_into,
    regressor_into,
)
from prr_experiments.robot.geometry import N_PARAMETERS


@jit(inline=True)
def saturate(params, force, signals):
    """Clip the motor torques to ``params.torque_limit`` and write the applied torques and
    slider forces into ``signals``."""
    ratio = params.transmission_ratio
    for leg in range(3):
        limit = params.torque_limit[leg]
        torque = min(max(force[leg] / ratio, -limit), limit)
        signals.torque[leg] = torque
        signals.force[leg] = torque * ratio


@jit
def controller_step(params, state, reference, q, q_dot, signals):
    """One sample of the controller: measurements in, motor torques out.

    Parameters
    ----------
    params : ControllerParams
        The controller's settings and model (read only).
    state : ControllerState
        What it keeps between samples; updated in place.
    reference : ReferenceSample
        ``X_d, X_d_dot, X_d_ddot`` at this sample.
    q, q_dot : ndarray, shape (3,)
        Measured slider positions (m) and velocities (m/s).
    signals : ControlSignals
        Written: this sample's torques (after saturation) and diagnostic signals.

    Returns
    -------
    ControlStatus
        ``OK`` or the reason the step could not be computed (then ``signals`` is incomplete).
    """
    desired = state.desired_terms
    # Only PD's feedforward needs the inertia basis at the reference.
    feedforward = params.law == ControlLaw.PD and params.pd.feedforward
    reachable, q_d_dot, q_d_ddot = desired_joint_motion(
        params.geometry, reference, desired, feedforward
    )
    if not reachable:
        return ControlStatus.REFERENCE_UNREACHABLE
    measured = state.measured_terms
    jac = np.empty((3, 3))
    pose_status, pose_rate = estimate_pose(params, state.pose_estimate, q, q_dot, measured, jac)
    if pose_status == 1:
        return ControlStatus.FK_FAILED
    if pose_status == 2:
        return ControlStatus.SINGULAR

    q_d = desired.q
    # The sample's joint-space errors go straight into its signals (views of the run's log).
    tracking = signals.tracking_error
    tracking_rate = np.empty(3)
    synchronization = signals.synchronization_error
    sync_gain = params.sync.K_C
    rate = reference.rate
    for leg in range(3):
        signals.q_desired[leg] = q_d[leg]
        signals.q_dot_desired[leg] = q_d_dot[leg]
        tracking[leg] = q[leg] - q_d[leg]
        tracking_rate[leg] = q_dot[leg] - q_d_dot[leg]
        # eps = K_C (e_dot + J_P (J_P^-1 - J_Pd^-1) q_d_dot) = K_C (q_dot - J_P(q) X_d_dot)
        # (eq. 8)
        along = jac[leg, 0] * rate[0] + jac[leg, 1] * rate[1] + jac[leg, 2] * rate[2]
        synchronization[leg] = sync_gain[leg] * (q_dot[leg] - along)
        signals.pose_estimate[leg] = state.pose_estimate[leg]
        signals.prediction_error[leg] = 0.0
    motion = JointMotion(
        q_dot, q_d_dot, q_d_ddot, tracking, tracking_rate, synchronization, jac,
        measured.jacobian_rate,
    )  # fmt: skip
    sliding = signals.sliding_variable
    regressor = state.regressor
    if params.law == ControlLaw.PD:
        force = pd_law(params, reference, desired, tracking, tracking_rate)
        for leg in range(3):
            signals.coupled_error[leg] = tracking[leg]
            sliding[leg] = 0.0
    else:
        if params.law == ControlLaw.AS_LYAPUNOV:
            coupled, ref_rate, ref_accel = lyapunov_as_law(params, state, reference, motion)
        else:
            coupled, ref_rate, ref_accel = printed_as_law(params, state, reference, motion)
        for leg in range(3):
            sliding[leg] = q_dot[leg] - ref_rate[leg]  # r (eq. 12, first line)
            signals.coupled_error[leg] = coupled[leg]
        regressor_into(measured, ref_rate, ref_accel, regressor)
        if regressor.shape[1] > N_PARAMETERS:
            # Friction at the reference velocity u, as the inertial part (Slotine and Li).
            friction_regressor_into(ref_rate, params.estimator.coulomb_velocity, regressor)
        theta_hat = state.estimator.theta_hat
        force = np.empty(3)
        for leg in range(3):
            model = 0.0
            for c in range(theta_hat.shape[0]):
                model += regressor[leg, c] * theta_hat[c]
            # eq. 15
            force[leg] = (
                model - params.sync.K_r[leg] * sliding[leg] - params.sync.K_e[leg] * coupled[leg]
            )
    saturate(params, force, signals)
    if params.law != ControlLaw.PD and params.estimator.mode != EstimatorMode.NONE:
        prediction_error = update_estimate(
            params.estimator,
            params.period,
            state.samples[0] == 0,
            state.estimator,
            measured,
            pose_rate,
            regressor,
            sliding,
            state.applied_force,
        )
        signals.prediction_error[:] = prediction_error
    state.applied_force[:] = signals.force
    state.samples[0] += 1
    return ControlStatus.OK
