"""Closed-form kinematics of the P-R-R manipulator (SPEC 3.2), compiled with numba.

Every function is a pure function of the robot's
:class:`~prr_experiments.robot.records.GeometryRecord` and float arrays, written for numba's
nopython mode. Notation (per leg i):

* ``c_i = R(phi) b_i``: platform joint relative to the mass centre, fixed frame;
* ``B_i = P + c_i``; ``A_i = g_i + rho_i u_i``; ``d_i = B_i - A_i`` with ``|d_i| = L``;
* ``delta_i = d_i . u_i``: zero when the link is perpendicular to its guide;
* ``a_i = d_i^T [I_2, E c_i]``: row i of the "direct" matrix, so that ``J_P = diag(1/delta) A``.

Status codes returned by the core functions (0 means success) are the ``STATUS_*`` constants;
:mod:`prr_experiments.robot.model` turns them into exceptions.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit

STATUS_OK = 0
STATUS_UNREACHABLE = 1
STATUS_GUIDE_SINGULAR = 2
STATUS_PLATFORM_SINGULAR = 3
STATUS_FK_NOT_CONVERGED = 4
STATUS_STROKE_LIMIT = 5

#: Newton steps the forward kinematics may take before it reports non-convergence.
FK_MAX_ITERATIONS = 50


@jit(inline=True)
def _joint_offset(joints, leg, cos_phi, sin_phi):
    bx = joints[leg, 0]
    by = joints[leg, 1]
    return cos_phi * bx - sin_phi * by, sin_phi * bx + cos_phi * by


@jit(inline=True)
def _link_vector(points, directions, joints, leg, pose, rho, cos_phi, sin_phi):
    """Leg ``leg``'s link vector ``d = B - A`` for the platform at ``pose`` and the slider at
    ``rho``: ``(cx, cy, ux, uy, dx, dy)``, with ``c`` the platform joint's offset from the mass
    centre (fixed frame) and ``u`` the guide's direction."""
    cx, cy = _joint_offset(joints, leg, cos_phi, sin_phi)
    ux = directions[leg, 0]
    uy = directions[leg, 1]
    dx = pose[0] + cx - points[leg, 0] - rho * ux
    dy = pose[1] + cy - points[leg, 1] - rho * uy
    return cx, cy, ux, uy, dx, dy


@jit(inline=True)
def inverse_kinematics_into(geometry, pose, q_out):
    """Slider positions of a platform pose, written into ``q_out``.

    Parameters
    ----------
    geometry : GeometryRecord
        The robot's geometry record (:class:`prr_experiments.robot.records.GeometryRecord`).
    pose : ndarray, shape (3,)
        ``X = (x, y, phi)`` (m, m, rad).
    q_out : ndarray, shape (3,)
        Output slider positions ``rho_i`` (m).

    Returns
    -------
    status : int
        ``STATUS_OK`` or ``STATUS_UNREACHABLE``.
    leg : int
        The first leg that cannot reach the pose, -1 if none.
    """
    cos_phi = math.cos(pose[2])
    sin_phi = math.sin(pose[2])
    for leg in range(3):
        reachable, rho, _, _, _, _ = leg_slider_position(geometry, leg, pose, cos_phi, sin_phi)
        if not reachable:
            return STATUS_UNREACHABLE, leg
        q_out[leg] = rho
    return STATUS_OK, -1


@jit(inline=True)
def leg_slider_position(geometry, leg, pose, cos_phi, sin_phi):
    """Slider position of one leg at ``pose`` (``cos_phi``, ``sin_phi`` of its angle):
    ``(reachable, rho, cx, cy, wx, wy)`` with ``c`` the platform joint's offset from the mass
    centre in the fixed frame and ``w = X + c - g`` the joint relative to the guide's point
    (m); ``rho`` is NaN when the link cannot reach the guide."""
    cx, cy = _joint_offset(geometry.platform_joints, leg, cos_phi, sin_phi)
    ux = geometry.guide_directions[leg, 0]
    uy = geometry.guide_directions[leg, 1]
    wx = pose[0] + cx - geometry.guide_points[leg, 0]
    wy = pose[1] + cy - geometry.guide_points[leg, 1]
    along = wx * ux + wy * uy
    across = -wx * uy + wy * ux
    length = geometry.link_lengths[leg]
    radicand = length * length - across * across
    if not radicand >= 0.0:
        return False, math.nan, cx, cy, wx, wy
    return True, along + geometry.branches[leg] * math.sqrt(radicand), cx, cy, wx, wy


@jit(inline=True)
def leg_terms_into(geometry, pose, q, direct_rows, deltas):
    """Per-leg terms of a consistent ``(X, q)`` pair, written in place: ``direct_rows``
    ``a_i`` (3, 3) and ``deltas`` ``delta_i = d_i . u_i`` (3,)."""
    # Record fields read once per call, not once per leg.
    points, directions = geometry.guide_points, geometry.guide_directions
    joints = geometry.platform_joints
    cos_phi = math.cos(pose[2])
    sin_phi = math.sin(pose[2])
    for leg in range(3):
        cx, cy, ux, uy, dx, dy = _link_vector(
            points, directions, joints, leg, pose, q[leg], cos_phi, sin_phi
        )
        direct_rows[leg, 0] = dx
        direct_rows[leg, 1] = dy
        # d . (E c) with E the 90-degree rotation: E c = (-cy, cx).
        direct_rows[leg, 2] = -dx * cy + dy * cx
        deltas[leg] = dx * ux + dy * uy


@jit(inline=True)
def platform_conditioning(geometry, direct_rows):
    """Hadamard ratio of the scaled direct matrix, in [0, 1]; 0 at a type (ii) singularity.

    The rows ``a_i`` are made dimensionless (``d_i / L``, and the moment entry divided by
    ``L r_platform``), then ``|det| / prod |row|``: 1 when the rows are orthogonal, 0 when the
    three link lines meet in a point or are parallel and the platform can move with the sliders
    locked.
    """
    lengths = geometry.link_lengths
    platform_radius = geometry.platform_radius
    scaled = np.empty((3, 3))
    product = 1.0
    for leg in range(3):
        link_length = lengths[leg]
        scaled[leg, 0] = direct_rows[leg, 0] / link_length
        scaled[leg, 1] = direct_rows[leg, 1] / link_length
        scaled[leg, 2] = direct_rows[leg, 2] / (link_length * platform_radius)
        norm = math.sqrt(scaled[leg, 0] ** 2 + scaled[leg, 1] ** 2 + scaled[leg, 2] ** 2)
        product *= norm
    if product == 0.0:
        return 0.0
    return abs(det3(scaled)) / product


@jit(inline=True)
def det3(a):
    """Determinant of a 3x3 matrix."""
    return (
        a[0, 0] * (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1])
        - a[0, 1] * (a[1, 0] * a[2, 2] - a[1, 2] * a[2, 0])
        + a[0, 2] * (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0])
    )


@jit(inline=True)
def inverse3_into(a, out):
    """Inverse of a 3x3 matrix by cofactors, written into ``out``; returns the determinant.

    ``out`` is left untouched when the determinant is zero (the caller checks it).
    """
    det = det3(a)
    if det == 0.0:
        return det
    inv_det = 1.0 / det
    out[0, 0] = (a[1, 1] * a[2, 2] - a[1, 2] * a[2, 1]) * inv_det
    out[0, 1] = (a[0, 2] * a[2, 1] - a[0, 1] * a[2, 2]) * inv_det
    out[0, 2] = (a[0, 1] * a[1, 2] - a[0, 2] * a[1, 1]) * inv_det
    out[1, 0] = (a[1, 2] * a[2, 0] - a[1, 0] * a[2, 2]) * inv_det
    out[1, 1] = (a[0, 0] * a[2, 2] - a[0, 2] * a[2, 0]) * inv_det
    out[1, 2] = (a[0, 2] * a[1, 0] - a[0, 0] * a[1, 2]) * inv_det
    out[2, 0] = (a[1, 0] * a[2, 1] - a[1, 1] * a[2, 0]) * inv_det
    out[2, 1] = (a[0, 1] * a[2, 0] - a[0, 0] * a[2, 1]) * inv_det
    out[2, 2] = (a[0, 0] * a[1, 1] - a[0, 1] * a[1, 0]) * inv_det
    return det


@jit(inline=True)
def velocity_maps_into(
    geometry,
    pose,
    pose_rate,
    q,
    jac,
    jac_rate,
    link_vel,
    link_vel_rate,
    link_spin,
    link_spin_rate,
):
    """Velocity maps of every body and their time derivatives, in closed form.

    For the consistent state ``(X, X_dot)`` with slider positions ``q``, writes:

    * ``jac`` (3, 3): ``J_P``, ``q_dot = J_P X_dot`` (paper eq. 1); ``jac_rate``: ``dJ_P/dt``;
    * ``link_vel`` (3, 2, 3): ``V_i``, velocity of link i's mass centre (its midpoint) is
      ``V_i X_dot``; ``link_vel_rate``: ``dV_i/dt``;
    * ``link_spin`` (3, 3): row ``w_i``, link i's angular rate is ``w_i . X_dot``;
      ``link_spin_rate``: ``dw_i/dt``.

    Returns ``delta`` of the leg closest to a type (i) singularity divided by ``L``, signed as
    computed, so callers can check it without recomputing.
    """
    # One pass over the legs, kept long on purpose: this runs twice a control sample (state
    # terms at the reference and at the measured pose), and numba prunes the records' reference
    # counts only in a function that reads their fields once (docs/architecture.md).
    points, directions = geometry.guide_points, geometry.guide_directions
    joints = geometry.platform_joints
    cos_phi = math.cos(pose[2])
    sin_phi = math.sin(pose[2])
    phi_rate = pose_rate[2]
    lengths = geometry.link_lengths
    min_ratio = np.inf
    for leg in range(3):
        link_length = lengths[leg]
        inv_length_sq = 1.0 / (link_length * link_length)
        cx, cy, ux, uy, dx, dy = _link_vector(
            points, directions, joints, leg, pose, q[leg], cos_phi, sin_phi
        )
        ecx = -cy
        ecy = cx
        delta = dx * ux + dy * uy
        if abs(delta) < abs(min_ratio) * link_length:
            min_ratio = delta / link_length
        a0 = dx
        a1 = dy
        a2 = dx * ecx + dy * ecy
        j0 = a0 / delta
        j1 = a1 / delta
        j2 = a2 / delta
        jac[leg, 0] = j0
        jac[leg, 1] = j1
        jac[leg, 2] = j2
        # Joint B_i velocity [I_2, E c_i] X_dot; slider rate from the Jacobian row.
        bdx = pose_rate[0] + phi_rate * ecx
        bdy = pose_rate[1] + phi_rate * ecy
        rho_rate = j0 * pose_rate[0] + j1 * pose_rate[1] + j2 * phi_rate
        ddx = bdx - rho_rate * ux
        ddy = bdy - rho_rate * uy
        delta_rate = ddx * ux + ddy * uy
        # d/dt (E c) = -phi_dot c.
        a0d = ddx
        a1d = ddy
        a2d = ddx * ecx + ddy * ecy - phi_rate * (dx * cx + dy * cy)
        jd0 = a0d / delta - a0 * delta_rate / (delta * delta)
        jd1 = a1d / delta - a1 * delta_rate / (delta * delta)
        jd2 = a2d / delta - a2 * delta_rate / (delta * delta)
        jac_rate[leg, 0] = jd0
        jac_rate[leg, 1] = jd1
        jac_rate[leg, 2] = jd2
        # K_B = [[1, 0, ecx], [0, 1, ecy]], dK_B/dt = [[0, 0, -phi_dot cx], [0, 0, -phi_dot cy]].
        kb = ((1.0, 0.0, ecx), (0.0, 1.0, ecy))
        kbd = ((0.0, 0.0, -phi_rate * cx), (0.0, 0.0, -phi_rate * cy))
        jrow = (j0, j1, j2)
        jdrow = (jd0, jd1, jd2)
        u = (ux, uy)
        # Link midpoint: (A_dot + B_dot) / 2 = (u J + K_B) X_dot / 2.
        for r in range(2):
            for c in range(3):
                link_vel[leg, r, c] = 0.5 * (u[r] * jrow[c] + kb[r][c])
                link_vel_rate[leg, r, c] = 0.5 * (u[r] * jdrow[c] + kbd[r][c])
        # Link angle: beta_dot = (E d) . d_dot / L^2 with d_dot = (K_B - u J) X_dot.
        edx = -dy
        edy = dx
        eddx = -ddy
        eddy = ddx
        for c in range(3):
            dmap0 = kb[0][c] - ux * jrow[c]
            dmap1 = kb[1][c] - uy * jrow[c]
            dmapd0 = kbd[0][c] - ux * jdrow[c]
            dmapd1 = kbd[1][c] - uy * jdrow[c]
            link_spin[leg, c] = (edx * dmap0 + edy * dmap1) * inv_length_sq
            link_spin_rate[leg, c] = (
                eddx * dmap0 + eddy * dmap1 + edx * dmapd0 + edy * dmapd1
            ) * inv_length_sq
    return min_ratio


@jit
def forward_kinematics_into(geometry, q, guess, pose_out, tolerance, max_iterations):
    """Platform pose of the slider positions ``q`` by Newton iteration on the inverse kinematics.

    Starts from ``guess`` (warm start: the last solution). Each Newton step solves
    ``J_P dX = IK(X) - q``; a step that leaves the reachable set is halved until it does not.

    Returns
    -------
    status : int
        ``STATUS_OK``, ``STATUS_FK_NOT_CONVERGED``, ``STATUS_UNREACHABLE`` (the guess itself) or
        ``STATUS_GUIDE_SINGULAR`` (``J_P`` not invertible at an iterate).
    iterations : int
        Newton steps taken.
    """
    # One allocation for every work array (views of it cost nothing): this runs every sample.
    work = np.empty((9, 3))
    jac = work[0:3]
    jac_inv = work[3:6]
    q_trial = work[6]
    residual = work[7]
    trial = work[8]
    for k in range(3):
        pose_out[k] = guess[k]
    status, _ = inverse_kinematics_into(geometry, pose_out, q_trial)
    if status != STATUS_OK:
        return STATUS_UNREACHABLE, 0
    for iteration in range(max_iterations + 1):
        worst = 0.0
        for k in range(3):
            residual[k] = q_trial[k] - q[k]
            worst = max(worst, abs(residual[k]))
        if worst <= tolerance:
            return STATUS_OK, iteration
        if iteration == max_iterations:
            break
        jacobian_into(geometry, pose_out, q_trial, jac)
        if inverse3_into(jac, jac_inv) == 0.0 or not np.all(np.isfinite(jac)):
            return STATUS_GUIDE_SINGULAR, iteration
        step = 1.0
        for _ in range(30):
            for k in range(3):
                trial[k] = pose_out[k] - step * (
                    jac_inv[k, 0] * residual[0]
                    + jac_inv[k, 1] * residual[1]
                    + jac_inv[k, 2] * residual[2]
                )
            status, _ = inverse_kinematics_into(geometry, trial, q_trial)
            if status == STATUS_OK:
                break
            step *= 0.5
        if status != STATUS_OK:
            return STATUS_FK_NOT_CONVERGED, iteration
        for k in range(3):
            pose_out[k] = trial[k]
    return STATUS_FK_NOT_CONVERGED, max_iterations


@jit(inline=True)
def jacobian_into(geometry, pose, q, jac):
    """``J_P`` (3, 3) of the consistent pair ``(X, q)``, written into ``jac``.

    Returns the smallest ``|delta_i| / L`` (0 means ``J_P`` does not exist).
    """
    # Record fields read once per call, not once per leg.
    points, directions = geometry.guide_points, geometry.guide_directions
    joints = geometry.platform_joints
    lengths = geometry.link_lengths
    cos_phi = math.cos(pose[2])
    sin_phi = math.sin(pose[2])
    smallest = np.inf
    for leg in range(3):
        cx, cy, ux, uy, dx, dy = _link_vector(
            points, directions, joints, leg, pose, q[leg], cos_phi, sin_phi
        )
        delta = dx * ux + dy * uy
        smallest = min(smallest, abs(delta) / lengths[leg])
        jac[leg, 0] = dx / delta
        jac[leg, 1] = dy / delta
        jac[leg, 2] = (-dx * cy + dy * cx) / delta
    return smallest
