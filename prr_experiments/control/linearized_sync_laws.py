"""The linearized feedback (:mod:`.linear_feedback`) of the synchronization family's new laws
(SPEC 15): leg cross-coupling and contouring control, each with its diagonal partner, at rest
at a pose with the estimator frozen (``docs/controllers.md``, "The sampled-data limit").

Unlike PD and the A-S family their gains couple the legs: the matrices here are full.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from prr_experiments.control.gains import diagonal_part, leg_laplacian, scalar_gain
from prr_experiments.control.linear_feedback import (
    LawStates,
    LinearFeedback,
    OperatingPoint,
    linear_feedback,
    linearize,
    register_linearization,
)
from prr_experiments.control.linearized_laws import leg_gain, require

#: The keys each kind's settings need (the rest of a config option's keys are ignored).
NEEDED = {
    "cross_coupled": ("K_r", "K_e", "Lambda", "beta"),
    "contouring": ("base", "K_c", "K_cd", "v_min"),
}
#: Contouring's base law -> the controller kind whose linearization it is.
CONTOURING_BASES = {"adaptive": "adaptive", "pd": "pd"}


@register_linearization("cross_coupled")
def cross_coupled_feedback(settings: Mapping[str, object], point: OperatingPoint):
    """Leg cross-coupling: :func:`coupled_feedback` on ``L``."""
    return coupled_feedback(settings, point, leg_laplacian())


@register_linearization("cross_coupled_diagonal")
def cross_coupled_partner_feedback(settings: Mapping[str, object], point: OperatingPoint):
    """Its diagonal partner: :func:`coupled_feedback` on ``diag(L) = 2 I``."""
    return coupled_feedback(settings, point, diagonal_part(leg_laplacian()))


def coupled_feedback(
    settings: Mapping[str, object], point: OperatingPoint, coupling: np.ndarray
) -> LinearFeedback:
    """The cross-coupled adaptive law on the coupling ``C`` (3, 3).

    ``e*_L = e + beta x`` with the law's integral ``x_k = T sum_{j<k} C e_j``,
    ``r = e_dot + (beta C + Lambda) e + Lambda beta x`` and ``u_dot - q_d_ddot =
    -(beta C + Lambda) e_dot - Lambda beta C e``, so ``-K_r r - K_e e*_L`` gives
    ``G_v = K_r``, ``G_p = K_r (beta C + Lambda) + K_e``, ``G_x = (K_r Lambda + K_e) beta``,
    and the model term ``A_v = beta C + Lambda``, ``A_p = Lambda beta C``. With ``C = L`` the
    integral's common mode is never driven (``(1, 1, 1)^T L = 0``), an eigenvalue 1 that the
    analysis leaves out.
    """
    require("cross_coupled", settings, NEEDED["cross_coupled"])
    K_r = np.diag(leg_gain("K_r", settings["K_r"]))
    K_e = np.diag(leg_gain("K_e", settings["K_e"]))
    lam = np.diag(leg_gain("Lambda", settings["Lambda"]))
    beta = scalar_gain("beta", settings["beta"], "1/s")
    integral = LawStates(
        transition=np.eye(3),
        from_error=point.period * coupling,
        from_rate=np.zeros((3, 3)),
        force_gain=(K_r @ lam + K_e) * beta,
        model_gain=np.zeros((3, 3)),
    )
    return linear_feedback(
        K_r @ (beta * coupling + lam) + K_e,
        K_r,
        model_position=beta * lam @ coupling,
        model_velocity=beta * coupling + lam,
        states=integral,
    )


def contour_gain(point: OperatingPoint, v_min: float) -> np.ndarray:
    """``A = J_P^-T P J_P^-1`` (3, 3, dimensionless: a task-space gain's joint-space image) at
    ``point``: ``P = n n^T`` on ``x, y`` for the normal ``n`` of the path's direction there,
    the identity on ``x, y`` at or below the path speed ``v_min`` (m/s)."""
    inverse = np.linalg.inv(point.jacobian)
    projection = np.zeros((3, 3))
    velocity = point.rate[:2]
    speed = float(np.hypot(*velocity))
    if speed > v_min:
        normal = np.array([-velocity[1], velocity[0]]) / speed
        projection[:2, :2] = np.outer(normal, normal)
    else:
        projection[:2, :2] = np.eye(2)
    return inverse.T @ projection @ inverse


@register_linearization("contouring")
def contouring_feedback(settings: Mapping[str, object], point: OperatingPoint):
    """Contouring control: :func:`corrected_feedback` with the whole ``A``."""
    return corrected_feedback(settings, point, diagonal=False)


@register_linearization("contouring_diagonal")
def contouring_partner_feedback(settings: Mapping[str, object], point: OperatingPoint):
    """Its diagonal partner: :func:`corrected_feedback` with ``diag(A)``."""
    return corrected_feedback(settings, point, diagonal=True)


def corrected_feedback(
    settings: Mapping[str, object], point: OperatingPoint, diagonal: bool
) -> LinearFeedback:
    """The base law's linearization plus the correction ``-K_c A e - K_cd A e_dot``
    (:func:`contour_gain`; ``diagonal``: ``diag(A)``)."""
    require("contouring", settings, NEEDED["contouring"])
    base = settings["base"]
    if base not in CONTOURING_BASES:
        raise ValueError(f"base = {base!r} is not allowed; allowed: {list(CONTOURING_BASES)}")
    base_settings = {"K_C": 1.0, **settings}  # K_C: plain adaptive control's, unused at Gamma 0
    own = linearize(CONTOURING_BASES[base], base_settings, point)
    gain = contour_gain(point, scalar_gain("v_min", settings["v_min"], "m/s"))
    if diagonal:
        gain = diagonal_part(gain)
    K_c = scalar_gain("K_c", settings["K_c"], "N/m")
    K_cd = scalar_gain("K_cd", settings["K_cd"], "N s/m")
    return own._replace(position=own.position + K_c * gain, velocity=own.velocity + K_cd * gain)
