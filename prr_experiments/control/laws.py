"""The pieces of a controller step, compiled: the desired joint motion, the controller's own
pose estimate, and one function per control law (PD, printed A-S, Lyapunov A-S).

Equations and every deviation from the paper: ``docs/controllers.md``. Vectors over the legs
have shape (3,) in SI units (m, m/s, m/s^2, N).
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.records import AccelerationEstimate
from prr_experiments.robot.dynamics import slider_force_into, state_terms_into
from prr_experiments.robot.kinematics import (
    FK_MAX_ITERATIONS,
    STATUS_OK,
    forward_kinematics_into,
    inverse3_into,
    jacobian_into,
)
from prr_experiments.robot.linalg import mat_vec


@jit(inline=True)
def desired_joint_motion(geometry, reference, desired, with_basis):
    """``(ok, q_d_dot, q_d_ddot)`` of the reference sample; ``desired`` (StateTerms) is filled
    at ``(X_d, X_d_dot)`` (so ``desired.q`` is ``q_d``), its inertia basis only if
    ``with_basis``. ``ok`` is False if ``X_d`` is unreachable."""
    status, _, _ = state_terms_into(geometry, reference.pose, reference.rate, desired, with_basis)
    if status != STATUS_OK:
        return False, np.zeros(3), np.zeros(3)
    jac_d = desired.jacobian
    jac_rate = desired.jacobian_rate
    rate, accel = reference.rate, reference.accel
    motion = np.empty((2, 3))
    q_d_dot = motion[0]
    q_d_ddot = motion[1]
    for leg in range(3):
        q_d_dot[leg] = jac_d[leg, 0] * rate[0] + jac_d[leg, 1] * rate[1] + jac_d[leg, 2] * rate[2]
        q_d_ddot[leg] = (
            jac_d[leg, 0] * accel[0]
            + jac_d[leg, 1] * accel[1]
            + jac_d[leg, 2] * accel[2]
            + jac_rate[leg, 0] * rate[0]
            + jac_rate[leg, 1] * rate[1]
            + jac_rate[leg, 2] * rate[2]
        )
    return True, q_d_dot, q_d_ddot


@jit(inline=True)
def estimate_pose(params, pose_estimate, q, q_dot, measured, jac):
    """The controller's pose from its measurements: forward kinematics warm-started at
    ``pose_estimate`` (updated in place), ``J_P`` into ``jac`` and ``X_hat_dot = J_P^-1 q_dot``;
    ``measured`` (StateTerms) is filled at ``(X_hat, X_hat_dot)``.

    Returns ``(status, pose_rate)`` with status 0 (ok), 1 (forward kinematics failed) or 2
    (``J_P`` singular).
    """
    pose = np.empty(3)
    fk_status, _ = forward_kinematics_into(
        params.geometry, q, pose_estimate, pose, params.fk_tolerance, FK_MAX_ITERATIONS
    )
    if fk_status != STATUS_OK:
        return 1, np.zeros(3)
    pose_estimate[:] = pose
    jac_inv = np.empty((3, 3))
    if jacobian_into(params.geometry, pose, q, jac) == 0.0 or inverse3_into(jac, jac_inv) == 0.0:
        return 2, np.zeros(3)
    pose_rate = mat_vec(jac_inv, q_dot)
    state_terms_into(params.geometry, pose, pose_rate, measured)
    return 0, pose_rate


@jit(inline=True)
def pd_law(params, reference, desired, tracking, tracking_rate):
    """Slider forces of joint-space PD, ``F_a = -K_p e - K_d e_dot`` plus, with feedforward, the
    nominal inverse dynamics of the reference."""
    force = -params.pd.K_p * tracking - params.pd.K_d * tracking_rate
    if params.pd.feedforward:
        feedforward = np.empty(3)
        slider_force_into(
            desired, params.theta_nominal, reference.rate, reference.accel, feedforward
        )
        force += feedforward
    return force


@jit(inline=True)
def filtered_acceleration(params, state, q_dot):
    """``q_ddot`` estimate: backward difference of the measured velocity through a first-order
    filter of rate ``acceleration_filter_rate`` (zero at the first sample, which is at rest);
    updates the filter in ``state``."""
    dt = params.period
    alpha = math.exp(-params.sync.acceleration_filter_rate * dt)
    first = state.samples[0] == 0
    estimate = np.empty(3)
    for leg in range(3):
        raw = 0.0 if first else (q_dot[leg] - state.previous_q_dot[leg]) / dt
        value = alpha * state.acceleration_estimate[leg] + (1.0 - alpha) * raw
        state.acceleration_estimate[leg] = value
        state.previous_q_dot[leg] = q_dot[leg]
        estimate[leg] = value
    return estimate


@jit(inline=True)
def printed_as_law(params, state, reference, motion):
    """Eqs. 10-12 as printed: ``(e*, u, u_dot)``.

    ``e* = e + Gamma eps``, ``u = q_d_dot - Gamma e_dot - Lambda e*``. ``u_dot`` needs
    ``q_ddot``, which no sensor gives (SPEC 5.2): by default ``q_d_ddot`` stands in for it (so
    ``e_ddot = 0``), or a filtered difference of the measured velocity.
    """
    gamma = params.sync.Gamma
    lam = params.sync.Lambda
    tracking, tracking_rate, eps = motion.tracking, motion.tracking_rate, motion.synchronization
    q_d_dot, q_d_ddot = motion.q_d_dot, motion.q_d_ddot
    jac, jac_rate = motion.jacobian, motion.jacobian_rate
    accel = q_d_ddot
    if params.sync.acceleration_estimate == AccelerationEstimate.FILTERED_DIFFERENCE:
        accel = filtered_acceleration(params, state, motion.q_dot)
    rate, pose_accel = reference.rate, reference.accel
    sync_gain = params.sync.K_C
    out = np.empty((3, 3))  # one allocation for the three results
    coupled, ref_rate, ref_accel = out[0], out[1], out[2]
    for leg in range(3):
        coupled[leg] = tracking[leg] + gamma[leg] * eps[leg]  # e* (eq. 10)
        ref_rate[leg] = q_d_dot[leg] - gamma[leg] * tracking_rate[leg] - lam[leg] * coupled[leg]
        along = (
            jac_rate[leg, 0] * rate[0]
            + jac_rate[leg, 1] * rate[1]
            + jac_rate[leg, 2] * rate[2]
            + jac[leg, 0] * pose_accel[0]
            + jac[leg, 1] * pose_accel[1]
            + jac[leg, 2] * pose_accel[2]
        )
        sync_rate = sync_gain[leg] * (accel[leg] - along)
        coupled_rate = tracking_rate[leg] + gamma[leg] * sync_rate
        ref_accel[leg] = (
            q_d_ddot[leg] - gamma[leg] * (accel[leg] - q_d_ddot[leg]) - lam[leg] * coupled_rate
        )
    return coupled, ref_rate, ref_accel


@jit(inline=True)
def lyapunov_as_law(params, state, reference, motion):
    """The A-S variant whose Lyapunov argument holds: ``(e*, u, u_dot)``.

    ``e* = e + Gamma sigma`` with ``sigma`` the integral of ``eps`` (kept in ``state``); the
    reference velocity ``u = (I + K_B)^-1 (q_d_dot + K_B J_P X_d_dot - Lambda e*)``,
    ``K_B = Gamma K_C``, needs only ``q``, so ``r = q_dot - u`` satisfies
    ``(I + K_B) r = e*_dot + Lambda e*`` exactly and ``u_dot`` needs no acceleration.
    """
    gamma = params.sync.Gamma
    lam = params.sync.Lambda
    sync_gain = params.sync.K_C
    tracking, tracking_rate, eps = motion.tracking, motion.tracking_rate, motion.synchronization
    q_d_dot, q_d_ddot = motion.q_d_dot, motion.q_d_ddot
    jac, jac_rate = motion.jacobian, motion.jacobian_rate
    sigma = state.sync_integral
    if state.samples[0] == 0:
        # sigma integrates eps = K_C (e_dot + ...): start it at K_C e so that an initial
        # error is not frozen into e* (with a resting reference sigma = K_C e exactly).
        for leg in range(3):
            sigma[leg] = sync_gain[leg] * tracking[leg]
    coupled = tracking + gamma * sigma
    coupling = gamma * sync_gain
    ref_rate = (q_d_dot + coupling * mat_vec(jac, reference.rate) - lam * coupled) / (
        1.0 + coupling
    )
    coupled_rate = tracking_rate + gamma * eps
    ref_accel = (
        q_d_ddot
        + coupling * (mat_vec(jac_rate, reference.rate) + mat_vec(jac, reference.accel))
        - lam * coupled_rate
    ) / (1.0 + coupling)
    for leg in range(3):
        sigma[leg] += params.period * eps[leg]
    return coupled, ref_rate, ref_accel
