"""The plant's forward-dynamics terms in one pass: a second derivation of ``M(X)`` and
``n(X, X_dot)``, fused for speed.

:mod:`prr_experiments.robot.dynamics` builds ``M`` and ``n`` from the inertia basis (what the
controllers' regressors need); the compiled plant needs only ``M`` and ``n = N X_dot`` for one
``theta``, and forming the ten (3, 3) basis matrices first is work it does not need (this runs
four times a period). So the same sums are contracted here as they are formed. It is a second
derivation of the same quantities, and ``tests/robot/test_dynamics.py`` checks that both
agree to rounding at random states; the plant is its only caller.
"""

from __future__ import annotations

import math

from prr_experiments._jit import jit
from prr_experiments.robot.kinematics import (
    STATUS_GUIDE_SINGULAR,
    STATUS_OK,
    STATUS_UNREACHABLE,
    leg_slider_position,
)


@jit(inline=True)
def mass_and_bias_into(geometry, theta, pose, pose_rate, jac_out, mass_out, bias_out):
    """The plant's forward-dynamics terms at ``(X, X_dot)`` in one pass, without the inertia
    basis: ``J_P`` into ``jac_out`` (3, 3), ``M(X)`` into ``mass_out`` (3, 3) and the bias
    ``n = N(X, X_dot) X_dot`` into ``bias_out`` (3,), for the parameters ``theta``.

    The same sums as :func:`inertia_basis_into` contracted with ``theta`` and ``X_dot`` as
    they are formed (``M = sum_b K_b^T M_b K_b``, ``n = sum_b K_b^T M_b K_b_dot X_dot``), so
    only vectors along ``X_dot`` are built: the link midpoint's bias acceleration
    ``V_i_dot X_dot = (u_i (J_i_dot . X_dot) - phi_dot^2 c_i) / 2`` and the link's
    ``w_i_dot . X_dot = (E d_i) . (-phi_dot^2 c_i - u_i (J_i_dot . X_dot)) / L^2`` (the term in
    ``d_i_dot`` vanishes: ``(E d_dot) . d_dot = 0``). This is what the closed loop integrates;
    :func:`state_terms_into` keeps the basis the controller's regressors need.

    Returns a kinematics status (``STATUS_OK``, ``STATUS_UNREACHABLE`` or
    ``STATUS_GUIDE_SINGULAR``).
    """
    # One pass over the legs, kept long on purpose: the plant's right-hand side (four a
    # period); split into calls it would pay numba's reference counting on every record field
    # (docs/architecture.md).
    directions = geometry.guide_directions
    lengths = geometry.link_lengths
    platform_mass, platform_inertia = theta[0], theta[1]
    link_mass, link_inertia, slider_mass = theta[2], theta[3], theta[4]
    cos_phi = math.cos(pose[2])
    sin_phi = math.sin(pose[2])
    xd, yd, phid = pose_rate[0], pose_rate[1], pose_rate[2]
    m00 = platform_mass
    m11 = platform_mass
    m22 = platform_inertia
    m01 = 0.0
    m02 = 0.0
    m12 = 0.0
    n0 = 0.0
    n1 = 0.0
    n2 = 0.0
    for leg in range(3):
        reachable, rho, cx, cy, wx, wy = leg_slider_position(geometry, leg, pose, cos_phi, sin_phi)
        if not reachable:
            return STATUS_UNREACHABLE
        link_length = lengths[leg]
        inv_length_sq = 1.0 / (link_length * link_length)
        ux = directions[leg, 0]
        uy = directions[leg, 1]
        ecx = -cy
        ecy = cx
        dx = wx - rho * ux
        dy = wy - rho * uy
        delta = dx * ux + dy * uy
        if delta == 0.0:
            return STATUS_GUIDE_SINGULAR
        a2 = dx * ecx + dy * ecy
        j0 = dx / delta
        j1 = dy / delta
        j2 = a2 / delta
        jac_out[leg, 0] = j0
        jac_out[leg, 1] = j1
        jac_out[leg, 2] = j2
        bdx = xd + phid * ecx
        bdy = yd + phid * ecy
        rho_rate = j0 * xd + j1 * yd + j2 * phid
        ddx = bdx - rho_rate * ux
        ddy = bdy - rho_rate * uy
        delta_rate = ddx * ux + ddy * uy
        a2d = ddx * ecx + ddy * ecy - phid * (dx * cx + dy * cy)
        # J_i_dot . X_dot, the slider's bias acceleration.
        rate_along = ddx * xd + ddy * yd + a2d * phid
        slider_bias = (rate_along - (dx * xd + dy * yd + a2 * phid) * delta_rate / delta) / delta
        # Link midpoint velocity map V_i = (u_i J_i + K_B) / 2, rows (v0, v1).
        v00 = 0.5 * (ux * j0 + 1.0)
        v01 = 0.5 * (ux * j1)
        v02 = 0.5 * (ux * j2 + ecx)
        v10 = 0.5 * (uy * j0)
        v11 = 0.5 * (uy * j1 + 1.0)
        v12 = 0.5 * (uy * j2 + ecy)
        spin_sq = phid * phid
        link_bias_x = 0.5 * (ux * slider_bias - spin_sq * cx)
        link_bias_y = 0.5 * (uy * slider_bias - spin_sq * cy)
        # Link spin row w_i = (E d) . (K_B - u J) / L^2 with E d = (-dy, dx).
        w0 = (-dy * (1.0 - ux * j0) + dx * (-uy * j0)) * inv_length_sq
        w1 = (-dy * (-ux * j1) + dx * (1.0 - uy * j1)) * inv_length_sq
        w2 = (-dy * (ecx - ux * j2) + dx * (ecy - uy * j2)) * inv_length_sq
        spin_bias = (
            -dy * (-spin_sq * cx - ux * slider_bias) + dx * (-spin_sq * cy - uy * slider_bias)
        ) * inv_length_sq
        m00 += link_mass * (v00 * v00 + v10 * v10) + link_inertia * w0 * w0 + slider_mass * j0 * j0
        m11 += link_mass * (v01 * v01 + v11 * v11) + link_inertia * w1 * w1 + slider_mass * j1 * j1
        m22 += link_mass * (v02 * v02 + v12 * v12) + link_inertia * w2 * w2 + slider_mass * j2 * j2
        m01 += link_mass * (v00 * v01 + v10 * v11) + link_inertia * w0 * w1 + slider_mass * j0 * j1
        m02 += link_mass * (v00 * v02 + v10 * v12) + link_inertia * w0 * w2 + slider_mass * j0 * j2
        m12 += link_mass * (v01 * v02 + v11 * v12) + link_inertia * w1 * w2 + slider_mass * j1 * j2
        link_part = link_mass * link_bias_x
        link_part_y = link_mass * link_bias_y
        spin_part = link_inertia * spin_bias
        slider_part = slider_mass * slider_bias
        n0 += v00 * link_part + v10 * link_part_y + w0 * spin_part + j0 * slider_part
        n1 += v01 * link_part + v11 * link_part_y + w1 * spin_part + j1 * slider_part
        n2 += v02 * link_part + v12 * link_part_y + w2 * spin_part + j2 * slider_part
    mass_out[0, 0] = m00
    mass_out[1, 1] = m11
    mass_out[2, 2] = m22
    mass_out[0, 1] = m01
    mass_out[1, 0] = m01
    mass_out[0, 2] = m02
    mass_out[2, 0] = m02
    mass_out[1, 2] = m12
    mass_out[2, 1] = m12
    bias_out[0] = n0
    bias_out[1] = n1
    bias_out[2] = n2
    return STATUS_OK
