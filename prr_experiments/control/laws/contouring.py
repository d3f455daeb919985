"""Contouring control (``controller=contouring``, SPEC 15): Koren's cross-coupled control
(1980) moved to the platform's path, added to a base law (plain adaptive control or PD), and
its diagonal partner (``contouring_diagonal``).

The path's tangent is ``t = p_d_dot / |p_d_dot|`` and its normal ``n`` (``t`` turned by +90
deg); the contour error is ``eps_c = n^T dp`` (below ``|p_d_dot| = v_min``: the whole
position error ``dp``), and the task-space correction ``w = -(K_c eps_c + K_cd eps_c_dot) n``
(no moment: the orientation error stays the base law's own channel) reaches the sliders as
``J_P^-T w`` at the controller's pose estimate. ``dp`` is the controller's first-order pose
error ``[J_P(X_hat)^-1 e]_xy`` (equal to ``p_hat - p_d`` to first order; a documented
deviation that makes the law linear in ``e`` and ``e_dot``, so that its diagonal partner is
exact): the correction is ``-K_c A e - K_cd A e_dot`` with ``A = J_P^-T P J_P^-1``,
``P = n n^T`` (or the identity on ``x, y`` below ``v_min``), and the partner keeps
``diag(A)``. Equations and limits: ``docs/controllers.md``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import NamedTuple

import numpy as np
from numba.extending import overload

from prr_experiments._jit import JIT_OPTIONS, jit
from prr_experiments.control.controller import Controller
from prr_experiments.control.gains import scalar_gain
from prr_experiments.control.laws.as_printed import PrintedASLaw, printed_force
from prr_experiments.control.laws.pd import PDLaw, pd_force
from prr_experiments.control.registry import register_law
from prr_experiments.robot.kinematics import inverse3_into
from prr_experiments.robot.linalg import mat_vec

#: The laws a contouring correction can be added to: their record -> their compiled force
#: ``force(law, memory, params, state, reference, motion, signals)``. Both have diagonal
#: joint-space gains (plain adaptive control: ``Gamma = 0``), so that the contouring law's
#: diagonal partner is its base plus the correction's diagonal.
BASE_FORCES = {PDLaw: pd_force, PrintedASLaw: printed_force}


class ContouringLaw(NamedTuple):
    """A base law's record and the contouring correction added to it.

    The law's memory is its base's (the correction remembers nothing).
    """

    base: NamedTuple  # PDLaw, or PrintedASLaw with Gamma = 0 (plain adaptive control)
    K_c: float  # N/m, on the contour error
    K_cd: float  # N s/m, on its rate
    v_min: float  # m/s: below this path speed the whole position error is corrected
    diagonal: bool  # the diagonal partner: only diag(J_P^-T P J_P^-1) is applied

    def new_memory(self) -> NamedTuple:
        """The base law's memory at rest."""
        return self.base.new_memory()


def base_force(base, memory, params, state, reference, motion, signals):
    """The slider forces (N, (3,)) of the base law ``base`` with its ``memory``; compiled code
    only (numba picks the base's force by the record's type, :data:`BASE_FORCES`)."""
    raise NotImplementedError("base_force runs in compiled code only")


@overload(base_force, jit_options=JIT_OPTIONS)
def _base_force(base, memory, params, state, reference, motion, signals):
    force = BASE_FORCES[base.instance_class]

    def run_base(base, memory, params, state, reference, motion, signals):
        return force(base, memory, params, state, reference, motion, signals)

    return run_base


@jit(inline=True)
def path_projection(path_rate, v_min):
    """``P`` (2, 2) with ``P dp = eps_c n``: ``n n^T`` for the path normal ``n`` of the
    platform's desired velocity ``path_rate[:2]`` (m/s), the identity when its speed is at most
    ``v_min`` (m/s; there the path has no usable direction and ``P dp`` is all of ``dp``)."""
    projection = np.empty((2, 2))
    speed = math.sqrt(path_rate[0] * path_rate[0] + path_rate[1] * path_rate[1])
    if speed > v_min:
        normal_x, normal_y = -path_rate[1] / speed, path_rate[0] / speed
        projection[0, 0] = normal_x * normal_x
        projection[0, 1] = normal_x * normal_y
        projection[1, 0] = normal_y * normal_x
        projection[1, 1] = normal_y * normal_y
    else:
        projection[0, 0], projection[0, 1] = 1.0, 0.0
        projection[1, 0], projection[1, 1] = 0.0, 1.0
    return projection


@jit(inline=True)
def contour_correction(law, motion, path_rate):
    """The contouring correction's slider forces (N, (3,)): ``J_P^-T w``, or only the
    diagonal of its joint-space gain (``law.diagonal``).

    ``w = -P (K_c dX_xy + K_cd dX_dot_xy)`` with the first-order pose error
    ``dX = J_P(X_hat)^-1 e`` and its rate ``J_P(X_hat)^-1 e_dot`` (``J_P`` held over the
    sample). ``J_P`` is not singular here: the step has checked it.
    """
    inverse = np.empty((3, 3))
    inverse3_into(motion.jacobian, inverse)
    projection = path_projection(path_rate, law.v_min)
    correction = np.empty(3)
    if law.diagonal:
        for leg in range(3):
            own = 0.0  # A_ii = sum_kl M_ki P_kl M_li, M = J_P^-1
            for k in range(2):
                for m in range(2):
                    own += inverse[k, leg] * projection[k, m] * inverse[m, leg]
            correction[leg] = (
                -(law.K_c * motion.tracking[leg] + law.K_cd * motion.tracking_rate[leg]) * own
            )
        return correction
    offset = mat_vec(inverse, motion.tracking)
    offset_rate = mat_vec(inverse, motion.tracking_rate)
    wrench = np.empty(2)  # the task-space force w (N); its moment is zero
    for k in range(2):
        wrench[k] = -(
            law.K_c * (projection[k, 0] * offset[0] + projection[k, 1] * offset[1])
            + law.K_cd * (projection[k, 0] * offset_rate[0] + projection[k, 1] * offset_rate[1])
        )
    for leg in range(3):
        correction[leg] = inverse[0, leg] * wrench[0] + inverse[1, leg] * wrench[1]
    return correction


@register_law(ContouringLaw)
@jit(inline=True)
def feedback(params, state, reference, motion, signals):
    """The base law's slider forces plus the contouring correction (N, (3,)); the signals
    (``eps``, ``e*``, ``r``) are the base law's."""
    law = params.law
    force = base_force(law.base, state.law, params, state, reference, motion, signals)
    correction = contour_correction(law, motion, reference.rate)
    for leg in range(3):
        force[leg] += correction[leg]
    return force


def contouring_controller(
    base: Controller,
    K_c: float = 92.6,
    K_cd: float = 161.5,
    v_min: float = 1e-3,
    diagonal: bool = False,
) -> Controller:
    """``base`` with Koren's contouring correction added: ``F = F_base + J_P^-T w``.

    Parameters
    ----------
    base : Controller
        Plain adaptive control (:func:`~prr_experiments.control.adaptive_controller`) or PD
        (:func:`~prr_experiments.control.pd_controller`); its model, rate, torque limit and
        estimator are the contouring controller's.
    K_c : float
        Contour stiffness (N/m, ``>= 0``). Default: A-S's joint-space position gain at the
        paper's gains, ``K_r Lambda + K_e = 51.12 N/m``, mapped to the path normal at the
        paper move's start (``n^T J_P^T J_P n = 1.811``).
    K_cd : float
        Contour damping (N s/m, ``>= 0``). Default: A-S's velocity gain, 89.19 N s/m, mapped
        the same way. With ``K_c = K_cd = 0`` the controller is ``base`` bit for bit.
    v_min : float
        Path speed (m/s, ``>= 0``) at or below which the whole position error is corrected.
        Default 1 mm/s, 0.045 % of the paper move's peak path speed.
    diagonal : bool
        The diagonal partner: only the diagonal of the correction's joint-space gains
        ``K_c J_P^-T P J_P^-1`` and ``K_cd J_P^-T P J_P^-1`` (``kind`` ``contouring_diagonal``).

    Raises
    ------
    ValueError
        A gain or ``v_min`` is not one finite number ``>= 0``, or ``base`` is not plain
        adaptive control or PD (its gains would not be diagonal).
    """
    law = base.params.law
    plain = isinstance(law, PDLaw) or (
        isinstance(law, PrintedASLaw) and not np.any(law.gains.Gamma)
    )
    if not plain:
        raise ValueError(
            f"base = {base.kind!r} is not allowed: contouring's base is plain adaptive control "
            "(Gamma = 0) or PD"
        )
    contour = ContouringLaw(
        base=law,
        K_c=scalar_gain("K_c", K_c, "N/m"),
        K_cd=scalar_gain("K_cd", K_cd, "N s/m"),
        v_min=scalar_gain("v_min", v_min, "m/s"),
        diagonal=bool(diagonal),
    )
    kind = "contouring_diagonal" if diagonal else "contouring"
    return dataclasses.replace(base, kind=kind, params=base.params._replace(law=contour))
