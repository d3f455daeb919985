"""The linearized feedback (:mod:`.linear_feedback`) of PD, the A-S laws (printed and
Lyapunov), plain adaptive and gain-matched adaptive control, at rest at a pose with the
estimator frozen (derivations: ``docs/controllers.md``, "The sampled-data limit").

Every gain is diagonal here, so each matrix is a diagonal one; the plant's and the model's
inertias couple the legs in the analysis, not in the law.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from prr_experiments.control.gains import matched_adaptive_gains, per_leg, printed_feedback_gains
from prr_experiments.control.laws.as_controllers import VARIANTS
from prr_experiments.control.laws.as_printed import ACCEL_ESTIMATES
from prr_experiments.control.linear_feedback import (
    LawStates,
    LinearFeedback,
    OperatingPoint,
    linear_feedback,
    register_linearization,
)

#: The keys each kind's settings need (the rest of a config option's keys are ignored).
NEEDED = {
    "pd": ("K_p", "K_d"),
    "as": ("K_r", "K_e", "Gamma", "Lambda", "K_C", "variant", "accel_estimate"),
    "adaptive": ("K_r", "K_e", "Lambda", "K_C"),
    "adaptive_matched": ("K_r", "K_e", "Gamma", "Lambda", "K_C"),
}


def leg_gain(name: str, value, positive: bool = True) -> np.ndarray:
    """:func:`~prr_experiments.control.gains.per_leg`, with a short way for a valid number
    (the tuner asks for thousands of linearizations a trial)."""
    if isinstance(value, float | int) and math.isfinite(value) and value >= 0.0:
        if value > 0.0 or not positive:
            return np.full(3, float(value))
    return per_leg(name, value, positive)


def _gains(K_r, K_e, Gamma, Lambda, K_C) -> tuple[np.ndarray, ...]:
    """The A-S gains checked, each (3,) (``Gamma >= 0``, the rest ``> 0``)."""
    return (
        leg_gain("K_r", K_r),
        leg_gain("K_e", K_e),
        leg_gain("Gamma", Gamma, positive=False),
        leg_gain("Lambda", Lambda),
        leg_gain("K_C", K_C),
    )


def require(kind: str, settings: Mapping[str, object], needed) -> None:
    """Refuse ``settings`` of controller ``kind`` that lack a key of ``needed``."""
    missing = [key for key in needed if key not in settings]
    if missing:
        raise ValueError(
            f"controller {kind!r} settings {sorted(settings)} are not allowed: they lack "
            f"{missing} (needed: {list(needed)})"
        )


@register_linearization("pd")
def pd_feedback(settings: Mapping[str, object], point: OperatingPoint) -> LinearFeedback:
    """PD: ``G_p = K_p``, ``G_v = K_d``; the feedforward does not depend on the errors."""
    require("pd", settings, NEEDED["pd"])
    return linear_feedback(
        np.diag(leg_gain("K_p", settings["K_p"])), np.diag(leg_gain("K_d", settings["K_d"]))
    )


@register_linearization("as")
def as_feedback(settings: Mapping[str, object], point: OperatingPoint) -> LinearFeedback:
    """A-S, printed (``desired`` or ``filtered_difference`` acceleration) or Lyapunov."""
    require("as", settings, NEEDED["as"])
    variant, estimate = settings["variant"], settings["accel_estimate"]
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r} is not allowed; allowed: {list(VARIANTS)}")
    if estimate not in ACCEL_ESTIMATES:
        raise ValueError(
            f"accel_estimate = {estimate!r} is not allowed; allowed: {list(ACCEL_ESTIMATES)}"
        )
    gains = [settings[key] for key in ("K_r", "K_e", "Gamma", "Lambda", "K_C")]
    if variant == "lyapunov":
        return lyapunov_feedback(*gains, point.period)
    rate = float(settings.get("accel_filter_rate", math.inf))
    return printed_feedback(*gains, point.period, rate if estimate != "desired" else None)


@register_linearization("adaptive")
def adaptive_feedback(settings: Mapping[str, object], point: OperatingPoint) -> LinearFeedback:
    """Plain adaptive control: the printed law at ``Gamma = 0``."""
    require("adaptive", settings, NEEDED["adaptive"])
    gains = [settings[key] for key in ("K_r", "K_e", "Lambda", "K_C")]
    return printed_feedback(gains[0], gains[1], 0.0, *gains[2:], point.period)


@register_linearization("adaptive_matched", "as_diagonal")
def matched_feedback(settings: Mapping[str, object], point: OperatingPoint) -> LinearFeedback:
    """Gain-matched plain adaptive control: the printed law at ``Gamma = 0`` with ``K_r'``,
    ``Lambda'`` of :func:`~prr_experiments.control.gains.matched_adaptive_gains`."""
    require("adaptive_matched", settings, NEEDED["adaptive_matched"])
    gains = [settings[key] for key in ("K_r", "K_e", "Gamma", "Lambda", "K_C")]
    matched = matched_adaptive_gains(*gains)
    K_r, K_e, Lambda = matched["K_r"], matched["K_e"], matched["Lambda"]
    return printed_feedback(K_r, K_e, 0.0, Lambda, settings["K_C"], point.period)


def printed_feedback(
    K_r, K_e, Gamma, Lambda, K_C, period: float, filter_rate: float | None = None
) -> LinearFeedback:
    """The printed A-S law (eqs. 10-15), ``Gamma = 0`` for plain adaptive control.

    ``-K_r r - K_e e*`` gives ``G_v = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C`` and
    ``G_p = K_r Lambda + K_e`` (:func:`~prr_experiments.control.gains.printed_feedback_gains`);
    the model term ``H_m u_dot`` gives ``A_v = Lambda`` and, with the filtered-difference
    acceleration ``a_k`` (``filter_rate`` w_f, rad/s; None: ``q_d_ddot`` is used), a further
    ``-H_m Gamma (1 + Lambda K_C) a_k``, where
    ``a_k = alpha a_{k-1} + (1 - alpha) (e_dot_k - e_dot_{k-1}) / T``, ``alpha = exp(-w_f T)``:
    the states are ``(a_{k-1}, e_dot_{k-1})`` (6,).

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C : float or array_like, shape (3,)
        The A-S gains (N s/m, N/m, s, 1/s, dimensionless), checked per leg.
    period : float
        ``T`` (s).
    """
    K_r, K_e, Gamma, Lambda, K_C = _gains(K_r, K_e, Gamma, Lambda, K_C)
    gains = printed_feedback_gains(K_r, K_e, Gamma, Lambda, K_C)
    if filter_rate is None:
        return linear_feedback(
            np.diag(gains.position), np.diag(gains.velocity), model_velocity=np.diag(Lambda)
        )
    alpha = math.exp(-filter_rate * period)
    step = (1.0 - alpha) / period  # of a_k per unit change of e_dot
    weight = Gamma * (1.0 + Lambda * K_C)  # of a_k in -(u_dot - q_d_ddot)
    eye, zero = np.eye(3), np.zeros((3, 3))
    states = LawStates(
        transition=np.block([[alpha * eye, -step * eye], [zero, zero]]),
        from_error=np.zeros((6, 3)),
        from_rate=np.vstack((step * eye, eye)),
        force_gain=np.zeros((3, 6)),
        model_gain=np.hstack((np.diag(weight * alpha), np.diag(-weight * step))),
    )
    return linear_feedback(
        np.diag(gains.position),
        np.diag(gains.velocity),
        model_velocity=np.diag(Lambda + weight * step),
        states=states,
    )


def lyapunov_feedback(K_r, K_e, Gamma, Lambda, K_C, period: float) -> LinearFeedback:
    """The Lyapunov A-S variant: ``e* = e + Gamma sigma``, ``sigma_{k+1} = sigma_k + T K_C
    e_dot_k`` (its state, (3,)), ``u = (I + K_B)^-1 (... - Lambda e*)``, ``K_B = Gamma K_C``.

    At rest ``r = e_dot + Lambda e* / (1 + K_B)`` and ``u_dot - q_d_ddot = -Lambda e_dot``, so
    ``G_v = K_r``, ``G_p = K_r Lambda / (1 + K_B) + K_e``, ``G_x = Gamma G_p`` on ``sigma``,
    ``A_v = Lambda``. Any ``e* = 0`` at rest is an equilibrium, also with ``e != 0``: the loop
    has an eigenvalue 1 (the offset of ``e`` from ``e*`` that only a moving reference removes,
    ``docs/controllers.md``), and its limits are those of its other modes.
    """
    K_r, K_e, Gamma, Lambda, K_C = _gains(K_r, K_e, Gamma, Lambda, K_C)
    position = K_r * Lambda / (1.0 + Gamma * K_C) + K_e
    states = LawStates(
        transition=np.eye(3),
        from_error=np.zeros((3, 3)),
        from_rate=np.diag(period * K_C),
        force_gain=np.diag(Gamma * position),
        model_gain=np.zeros((3, 3)),
    )
    return linear_feedback(
        np.diag(position), np.diag(K_r), model_velocity=np.diag(Lambda), states=states
    )
