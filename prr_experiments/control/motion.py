"""The joint-space motion every control law starts from, compiled: the reference mapped to the
joints, and the controller's own pose estimate from its measurements (it never sees the
plant's pose). Vectors over the legs have shape (3,) in SI units."""

from __future__ import annotations

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.records import ControlStatus
from prr_experiments.robot.dynamics import state_terms_into
from prr_experiments.robot.kinematics import (
    FK_MAX_ITERATIONS,
    STATUS_OK,
    forward_kinematics_into,
    inverse3_into,
    jacobian_into,
)
from prr_experiments.robot.linalg import mat_vec


# Both plain jit with arguments that do not name the law: compiled once for every law's step
# (inlined, numba compiled them again inside each law's; docs/architecture.md).
@jit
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


@jit
def estimate_pose(geometry, fk_tolerance, pose_estimate, q, q_dot, measured, jac):
    """The controller's pose from its measurements: forward kinematics warm-started at
    ``pose_estimate`` (updated in place), ``J_P`` into ``jac`` and ``X_hat_dot = J_P^-1 q_dot``;
    ``measured`` (StateTerms) is filled at ``(X_hat, X_hat_dot)``.

    Returns ``(status, pose_rate)``: a :class:`ControlStatus` (``OK``, ``FK_FAILED`` or
    ``SINGULAR`` when ``J_P`` is singular) and ``X_hat_dot``.
    """
    pose = np.empty(3)
    fk_status, _ = forward_kinematics_into(
        geometry, q, pose_estimate, pose, fk_tolerance, FK_MAX_ITERATIONS
    )
    if fk_status != STATUS_OK:
        return ControlStatus.FK_FAILED, np.zeros(3)
    for k in range(3):
        pose_estimate[k] = pose[k]
    jac_inv = np.empty((3, 3))
    if jacobian_into(geometry, pose, q, jac) == 0.0 or inverse3_into(jac, jac_inv) == 0.0:
        return ControlStatus.SINGULAR, np.zeros(3)
    pose_rate = mat_vec(jac_inv, q_dot)
    state_terms_into(geometry, pose, pose_rate, measured, True)
    return ControlStatus.OK, pose_rate
