"""Rigid-body dynamics and its linear parameterization (SPEC 3.3, 3.4), compiled with numba.

Each body b (platform, three links, three sliders) has a velocity map ``K_b(X)`` with body
velocity ``K_b X_dot`` and a constant planar inertia ``M_b``. Virtual work gives (paper eq. 3)

    M(X) X_ddot + n(X, X_dot) = J_P^T (F_a - f_v q_dot),
    M = sum K_b^T M_b K_b,   n = N X_dot,   N = sum K_b^T M_b K_b_dot.

Every inertia entry of ``M_b`` is one of the first five entries of
``theta = (m_P, I_P, m, I, m_s + J_m (2 pi / l)^2, f_v)``, so ``M = sum_k theta_k M^k`` and
``N = sum_k theta_k N^k`` with the *inertia basis* ``M^k, N^k`` computed once per state. The
joint-space model, the inverse and forward dynamics and the regressors are all built from that
basis, which makes ``Y theta`` equal to the inverse dynamics by construction. The compiled
plant integrates a second, fused derivation of ``M`` and ``n`` for speed
(:mod:`prr_experiments.robot.fused_dynamics`), tested against this one.

Joint space (paper eq. 4): with ``G_b = K_b J_P^-1``,
``H = J^-T M J^-1`` and ``C = J^-T (N - M J^-1 J_dot) J^-1`` (so ``H_dot - 2C`` is skew).
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot.kinematics import (
    STATUS_GUIDE_SINGULAR,
    STATUS_OK,
    inverse3_into,
    inverse_kinematics_into,
    velocity_maps_into,
)
from prr_experiments.robot.linalg import mat_mat, mat_vec
from prr_experiments.robot.records import N_INERTIAL, StateTerms

#: Index of viscous friction ``f_v`` in ``theta``.
FRICTION_INDEX = 5
#: The per-leg friction columns of a (3, 12) regressor (SPEC 13): Coulomb ``F_c,1..3`` from
#: this column, viscous ``f_v,1..3`` from the next three.
COULOMB_COLUMN = FRICTION_INDEX + 1
VISCOUS_COLUMN = COULOMB_COLUMN + 3


@jit(inline=True)
def inertia_basis_into(terms):
    """Fill ``terms.mass_basis`` and ``terms.bias_basis`` (``M^k``, ``N^k``, each (5, 3, 3))
    from the body velocity maps in ``terms``.

    ``M^k`` and ``N^k`` are the parts of ``M`` and ``N`` multiplied by ``theta_k``, for the five
    inertial parameters in the order of ``theta``.
    """
    jac, jac_rate = terms.jacobian, terms.jacobian_rate
    link_vel, link_vel_rate = terms.link_velocity, terms.link_velocity_rate
    link_spin, link_spin_rate = terms.link_spin, terms.link_spin_rate
    mass_basis, bias_basis = terms.mass_basis, terms.bias_basis
    for k in range(N_INERTIAL):
        for r in range(3):
            for c in range(3):
                mass_basis[k, r, c] = 0.0
                bias_basis[k, r, c] = 0.0
    # Platform: K = I_3, K_dot = 0.
    mass_basis[0, 0, 0] = 1.0
    mass_basis[0, 1, 1] = 1.0
    mass_basis[1, 2, 2] = 1.0
    for leg in range(3):
        for r in range(3):
            for c in range(3):
                # Link translation: sum over the two rows of V_i.
                mass_basis[2, r, c] += (
                    link_vel[leg, 0, r] * link_vel[leg, 0, c]
                    + link_vel[leg, 1, r] * link_vel[leg, 1, c]
                )
                bias_basis[2, r, c] += (
                    link_vel[leg, 0, r] * link_vel_rate[leg, 0, c]
                    + link_vel[leg, 1, r] * link_vel_rate[leg, 1, c]
                )
                mass_basis[3, r, c] += link_spin[leg, r] * link_spin[leg, c]
                bias_basis[3, r, c] += link_spin[leg, r] * link_spin_rate[leg, c]
                mass_basis[4, r, c] += jac[leg, r] * jac[leg, c]
                bias_basis[4, r, c] += jac[leg, r] * jac_rate[leg, c]


@jit
def new_state_terms():
    """Uninitialized :class:`StateTerms` work arrays for :func:`state_terms_into`."""
    return StateTerms(
        np.empty(3),
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.empty((3, 2, 3)),
        np.empty((3, 2, 3)),
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.empty((N_INERTIAL, 3, 3)),
        np.empty((N_INERTIAL, 3, 3)),
    )


@jit
def state_terms_into(geometry, pose, pose_rate, terms, with_basis=True):
    """Fill ``terms`` (a :class:`StateTerms`, from :func:`new_state_terms`) for ``(X, X_dot)``;
    without ``with_basis`` only ``q`` and the velocity maps (the inertia basis is left as it
    was).

    Returns ``(status, leg, min_delta_ratio)``: ``status`` is ``STATUS_OK`` or the inverse
    kinematics' failure with its ``leg``; ``min_delta_ratio`` is ``delta_i / L`` of the leg
    closest to a type (i) singularity.
    """
    status, leg = inverse_kinematics_into(geometry, pose, terms.q)
    if status != STATUS_OK:
        return status, leg, 0.0
    ratio = velocity_maps_into(
        geometry,
        pose,
        pose_rate,
        terms.q,
        terms.jacobian,
        terms.jacobian_rate,
        terms.link_velocity,
        terms.link_velocity_rate,
        terms.link_spin,
        terms.link_spin_rate,
    )
    if with_basis:
        inertia_basis_into(terms)
    return STATUS_OK, -1, ratio


@jit(inline=True)
def combine_basis_into(theta, basis, out):
    """``out = sum_k theta_k basis[k]`` over the five inertial parameters."""
    for r in range(3):
        for c in range(3):
            total = 0.0
            for k in range(N_INERTIAL):
                total += theta[k] * basis[k, r, c]
            out[r, c] = total


@jit(inline=True)
def joint_rate_into(terms, pose_rate, out):
    """Slider velocities ``q_dot = J_P X_dot`` (3,) from filled terms."""
    jac = terms.jacobian
    for leg in range(3):
        out[leg] = (
            jac[leg, 0] * pose_rate[0] + jac[leg, 1] * pose_rate[1] + jac[leg, 2] * pose_rate[2]
        )


@jit(inline=True)
def net_platform_acceleration_into(terms, theta, pose_rate, net_force, wrench, accel_out, scratch):
    """Forward dynamics ``X_ddot`` from filled terms, the *net* force on each slider along its
    guide (motor, friction and disturbance together, N) and a wrench on the platform
    ``(F_x, F_y, M_z)`` (N, N, N*m): ``M X_ddot = J_P^T F_net + w - N X_dot``.

    ``scratch`` is a (4, 3, 3) work array. Returns ``False`` when ``M`` is singular.
    """
    jac = terms.jacobian
    mass = scratch[0]
    bias = scratch[1]
    mass_inv = scratch[2]
    combine_basis_into(theta, terms.mass_basis, mass)
    combine_basis_into(theta, terms.bias_basis, bias)
    rhs = scratch[3, 0]
    for r in range(3):
        total = 0.0
        for leg in range(3):
            total += jac[leg, r] * net_force[leg]
        for c in range(3):
            total -= bias[r, c] * pose_rate[c]
        rhs[r] = total + wrench[r]
    if inverse3_into(mass, mass_inv) == 0.0:
        return False
    for r in range(3):
        accel_out[r] = mass_inv[r, 0] * rhs[0] + mass_inv[r, 1] * rhs[1] + mass_inv[r, 2] * rhs[2]
    return True


@jit(inline=True)
def platform_acceleration_into(terms, theta, pose_rate, force, accel_out, scratch):
    """Forward dynamics ``X_ddot`` from filled terms and slider forces ``F_a`` (N), with the
    model's viscous friction ``f_v q_dot`` (``theta[5]``) and no other external force.

    ``scratch`` is a (4, 3, 3) work array. Returns ``False`` when ``M`` is singular.
    """
    friction = theta[FRICTION_INDEX]
    joint_rate = np.empty(3)
    joint_rate_into(terms, pose_rate, joint_rate)
    net = np.empty(3)
    for leg in range(3):
        net[leg] = force[leg] - friction * joint_rate[leg]
    return net_platform_acceleration_into(
        terms, theta, pose_rate, net, np.zeros(3), accel_out, scratch
    )


@jit(inline=True)
def slider_force_into(terms, theta, pose_rate, pose_accel, force_out):
    """Inverse dynamics: slider forces ``F_a`` (N) for ``(X, X_dot, X_ddot)``.

    ``F_a = J^-T (M X_ddot + N X_dot) + f_v J X_dot``. Returns ``False`` if ``J_P`` is singular.
    """
    jac = terms.jacobian
    mk = terms.mass_basis
    nk = terms.bias_basis
    mass = np.empty((3, 3))
    bias = np.empty((3, 3))
    jac_inv = np.empty((3, 3))
    combine_basis_into(theta, mk, mass)
    combine_basis_into(theta, nk, bias)
    if inverse3_into(jac, jac_inv) == 0.0:
        return False
    generalized = np.empty(3)
    for r in range(3):
        total = 0.0
        for c in range(3):
            total += mass[r, c] * pose_accel[c] + bias[r, c] * pose_rate[c]
        generalized[r] = total
    for leg in range(3):
        total = 0.0
        for r in range(3):
            total += jac_inv[r, leg] * generalized[r]
        rate = jac[leg, 0] * pose_rate[0] + jac[leg, 1] * pose_rate[1] + jac[leg, 2] * pose_rate[2]
        force_out[leg] = total + theta[FRICTION_INDEX] * rate
    return True


@jit
def joint_space_into(terms, theta, inertia_out, coriolis_out):
    """Joint-space ``H`` and ``C`` (each (3, 3)) of paper eq. 4 from filled terms."""
    jac = terms.jacobian
    jac_rate = terms.jacobian_rate
    mk = terms.mass_basis
    nk = terms.bias_basis
    mass = np.empty((3, 3))
    bias = np.empty((3, 3))
    jac_inv = np.empty((3, 3))
    combine_basis_into(theta, mk, mass)
    combine_basis_into(theta, nk, bias)
    if inverse3_into(jac, jac_inv) == 0.0:
        return False
    # C = J^-T (N - M J^-1 J_dot) J^-1.
    inner = bias - mat_mat(mass, mat_mat(jac_inv, jac_rate))
    inertia_out[:, :] = mat_mat(mat_mat(jac_inv.T, mass), jac_inv)
    coriolis_out[:, :] = mat_mat(mat_mat(jac_inv.T, inner), jac_inv)
    return True


@jit(inline=True)
def _inverse_transpose_row(jac_inv, leg, vector):
    """Entry ``leg`` of ``J_P^-T vector``: a generalized force mapped to slider ``leg`` (N)."""
    return jac_inv[0, leg] * vector[0] + jac_inv[1, leg] * vector[1] + jac_inv[2, leg] * vector[2]


@jit
def regressor_into(terms, ref_rate, ref_accel, regressor_out):
    """Regressor ``Y(q, q_dot, u, u_dot)`` (3, 6) with ``H u_dot + C u + F_v u = Y theta``.

    ``terms`` hold the state ``(q, q_dot)`` (as ``X, X_dot``); ``ref_rate`` is ``u`` and
    ``ref_accel`` is ``u_dot`` (joint space, m/s and m/s^2). Column k of the inertial part is
    ``J^-T (M^k a + N^k v)`` with ``v = J^-1 u`` and ``a = J^-1 (u_dot - J_dot v)``.
    """
    jac = terms.jacobian
    jac_rate = terms.jacobian_rate
    mk = terms.mass_basis
    nk = terms.bias_basis
    work = np.empty((4, 3))
    jac_inv = np.empty((3, 3))
    if inverse3_into(jac, jac_inv) == 0.0:
        return False
    pose_ref_rate = work[0]
    pose_ref_accel = work[1]
    corrected = work[2]
    generalized = work[3]
    for r in range(3):
        pose_ref_rate[r] = (
            jac_inv[r, 0] * ref_rate[0] + jac_inv[r, 1] * ref_rate[1] + jac_inv[r, 2] * ref_rate[2]
        )
    for r in range(3):
        corrected[r] = ref_accel[r] - (
            jac_rate[r, 0] * pose_ref_rate[0]
            + jac_rate[r, 1] * pose_ref_rate[1]
            + jac_rate[r, 2] * pose_ref_rate[2]
        )
    for r in range(3):
        pose_ref_accel[r] = (
            jac_inv[r, 0] * corrected[0]
            + jac_inv[r, 1] * corrected[1]
            + jac_inv[r, 2] * corrected[2]
        )
    for k in range(N_INERTIAL):
        for r in range(3):
            total = 0.0
            for c in range(3):
                total += mk[k, r, c] * pose_ref_accel[c] + nk[k, r, c] * pose_ref_rate[c]
            generalized[r] = total
        for leg in range(3):
            regressor_out[leg, k] = _inverse_transpose_row(jac_inv, leg, generalized)
    for leg in range(3):
        regressor_out[leg, FRICTION_INDEX] = ref_rate[leg]
    return True


@jit(inline=True)
def friction_regressor_into(velocity, coulomb_velocity, out):
    """The per-leg friction columns 6-11 of a (3, 12) regressor at slider velocities
    ``velocity``: ``tanh(v_i / v_c)`` for ``F_c,i`` and ``v_i`` for ``f_v,i``, in row i only."""
    for leg in range(3):
        for c in range(COULOMB_COLUMN, VISCOUS_COLUMN + 3):
            out[leg, c] = 0.0
        out[leg, COULOMB_COLUMN + leg] = math.tanh(velocity[leg] / coulomb_velocity)
        out[leg, VISCOUS_COLUMN + leg] = velocity[leg]


@jit(inline=True)
def prediction_regressors_into(terms, pose_rate, momentum_out, coriolis_out, friction_out):
    """Acceleration-free regressors of the composite estimator (SPEC 5.3), each (3, 6).

    ``H q_dot = Y_H theta`` (``momentum_out``), ``C^T q_dot = Y_T theta`` (``coriolis_out``),
    ``F_v q_dot = Y_v theta`` (``friction_out``), so that
    ``H q_ddot + C q_dot + F_v q_dot = d/dt(Y_H theta) - Y_T theta + Y_v theta``.
    """
    jac = terms.jacobian
    jac_rate = terms.jacobian_rate
    mk = terms.mass_basis
    nk = terms.bias_basis
    # One work array for J^-1 and the three 3-vectors of each column (no allocation per k).
    work = np.empty((4, 3))
    jac_inv = np.empty((3, 3))
    if inverse3_into(jac, jac_inv) == 0.0:
        return False
    generalized = work[0]
    joint_momentum = work[1]
    coriolis_part = work[2]
    # J^-T M^k X_dot and J^-T (N^k^T X_dot - J_dot^T J^-T M^k X_dot).
    for k in range(N_INERTIAL):
        for r in range(3):
            generalized[r] = (
                mk[k, r, 0] * pose_rate[0] + mk[k, r, 1] * pose_rate[1] + mk[k, r, 2] * pose_rate[2]
            )
        for leg in range(3):
            joint_momentum[leg] = _inverse_transpose_row(jac_inv, leg, generalized)
        for r in range(3):
            total = 0.0
            for c in range(3):
                total += nk[k, c, r] * pose_rate[c] - jac_rate[c, r] * joint_momentum[c]
            coriolis_part[r] = total
        for leg in range(3):
            momentum_out[leg, k] = joint_momentum[leg]
            coriolis_out[leg, k] = _inverse_transpose_row(jac_inv, leg, coriolis_part)
            friction_out[leg, k] = 0.0
    for leg in range(3):
        momentum_out[leg, FRICTION_INDEX] = 0.0
        coriolis_out[leg, FRICTION_INDEX] = 0.0
        friction_out[leg, FRICTION_INDEX] = (
            jac[leg, 0] * pose_rate[0] + jac[leg, 1] * pose_rate[1] + jac[leg, 2] * pose_rate[2]
        )
    return True


@jit
def kinetic_energy(terms, theta, pose_rate):
    """Total kinetic energy ``X_dot^T M X_dot / 2`` (J), motor rotors included."""
    mk = terms.mass_basis
    mass = np.empty((3, 3))
    combine_basis_into(theta, mk, mass)
    return 0.5 * np.sum(pose_rate * mat_vec(mass, pose_rate))


@jit
def plant_derivative_into(geometry, theta, state, force, terms, scratch, out):
    """Right-hand side of the plant ``d/dt (X, X_dot) = (X_dot, X_ddot)`` for slider forces.

    ``state`` and ``out`` have shape (6,). Returns a kinematics status (``STATUS_OK`` on
    success) so the integrator can stop with a reason.
    """
    pose = state[:3]
    pose_rate = state[3:]
    status, _, _ = state_terms_into(geometry, pose, pose_rate, terms, True)
    if status != STATUS_OK:
        return status
    accel = out[3:]
    if not platform_acceleration_into(terms, theta, pose_rate, force, accel, scratch):
        return STATUS_GUIDE_SINGULAR
    out[0] = pose_rate[0]
    out[1] = pose_rate[1]
    out[2] = pose_rate[2]
    return STATUS_OK
