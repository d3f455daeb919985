"""Diagonal gains, checked, the printed A-S feedback written as ``e_dot`` and ``e`` gains, and
the diagonal partner's rule (SPEC 15).

Every gain of this project is a diagonal matrix, given as a scalar or one value per leg (the
synchronization family's coupling weights and task-space gains: one number).
:func:`printed_feedback_gains` is the one place the expansion of the printed A-S law
(SPEC 14, "Gain matching") is written; the matched plain adaptive controller, the feedback
decomposition, the sampled-data limit and the applied-gain metrics all take it from here.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np


def per_leg(name: str, value, positive: bool = True) -> np.ndarray:
    """A diagonal gain given as a scalar or three values, checked; returns shape (3,).

    Raises
    ------
    ValueError
        If ``value`` is not one or three finite numbers, each > 0 (``positive``) or >= 0.
    """
    array = np.asarray(value, dtype=float)
    if array.ndim > 1 or array.size not in (1, 3):
        raise ValueError(
            f"{name} = {array.tolist()} is not allowed: a number or three numbers (one per leg)"
        )
    array = np.broadcast_to(array, (3,)).copy()
    if not np.all(np.isfinite(array)) or (
        np.any(array <= 0.0) if positive else np.any(array < 0.0)
    ):
        allowed = "> 0" if positive else ">= 0"
        raise ValueError(
            f"{name} = {np.asarray(value).tolist()} is not allowed: each entry finite and {allowed}"
        )
    return array


def scalar_gain(name: str, value, unit: str) -> float:
    """A gain that is one number (a weight shared by the legs, or a task-space gain), checked.

    Raises
    ------
    ValueError
        If ``value`` is not one finite number ``>= 0``; the message names ``unit``.
    """
    number = np.asarray(value, dtype=float)
    if number.ndim != 0 or not np.isfinite(number) or number < 0.0:
        raise ValueError(
            f"{name} = {np.asarray(value).tolist()} is not allowed: one finite number >= 0 ({unit})"
        )
    return float(number)


class FeedbackGains(NamedTuple):
    """The printed A-S feedback ``-K_r r - K_e e*`` as gains on the leg errors, each (3,) or
    a float.

    ``-K_r r - K_e e* = -velocity e_dot - position e - coupling (J_P(X_d) - J_P(X_hat)) X_d_dot``.
    """

    velocity: np.ndarray  # K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C (N s/m)
    position: np.ndarray  # K_r Lambda + K_e (N/m)
    coupling: np.ndarray  # (K_r Lambda + K_e) Gamma K_C (N s/m), on the Jacobian difference


def printed_feedback_gains(K_r, K_e, Gamma, Lambda, K_C) -> FeedbackGains:
    """The ``e_dot``, ``e`` and coupling gains of the printed A-S law (SPEC 14).

    With ``eps = K_C (q_dot - J_P(X_hat) X_d_dot) = K_C (e_dot + (J_P(X_d) - J_P(X_hat)) X_d_dot)``,
    ``e* = e + Gamma eps`` and ``r = (1 + Gamma) e_dot + Lambda e*`` (eqs. 10-12 as printed),

        -K_r r - K_e e* = -[K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C] e_dot
                          - (K_r Lambda + K_e) e
                          - (K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot.

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C : float or ndarray, shape (3,)
        The A-S gains (N s/m, N/m, s, 1/s, dimensionless), leg by leg (diagonal matrices
        commute, so the expansion holds entry by entry; it would not for full matrices).
    """
    position = K_r * Lambda + K_e
    velocity = K_r * (1.0 + Gamma) + position * Gamma * K_C
    return FeedbackGains(velocity, position, position * Gamma * K_C)


def matched_adaptive_gains(K_r, K_e, Gamma, Lambda, K_C) -> dict[str, np.ndarray]:
    """Plain adaptive gains with the same ``e_dot`` and ``e`` feedback as A-S (SPEC 14).

    Plain adaptive control's feedback is ``-K_r' e_dot - (K_r' Lambda' + K_e') e``; equal
    ``e_dot`` and ``e`` gains to :func:`printed_feedback_gains` need

        K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C,
        Lambda' = K_r Lambda / K_r',    K_e' = K_e.

    The matched controller then differs from A-S only in the coupling term, in the ``u``
    inside ``Y theta_hat`` and in the adaptation law.

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C : float or array_like, shape (3,)
        The A-S gains (checked by :func:`per_leg`: a scalar or one value per leg).

    Returns
    -------
    dict
        ``K_r``, ``K_e``, ``Lambda`` of the matched plain adaptive controller, each (3,).
    """
    K_r = per_leg("K_r", K_r)
    K_e = per_leg("K_e", K_e)
    Gamma = per_leg("Gamma", Gamma, positive=False)
    Lambda = per_leg("Lambda", Lambda)
    K_C = per_leg("K_C", K_C)
    matched_K_r = printed_feedback_gains(K_r, K_e, Gamma, Lambda, K_C).velocity
    return {"K_r": matched_K_r, "K_e": K_e, "Lambda": K_r * Lambda / matched_K_r}


def leg_laplacian() -> np.ndarray:
    """The Laplacian ``L`` of the three legs' coupling graph, equal weights (Sun 2003), (3, 3).

    Each leg is coupled to the two others (the ring of three legs is the complete graph), so
    ``(L e)_i = 2 e_i - e_{i+1} - e_{i-1} = eps_i - eps_{i-1}`` with ``eps_i = e_i - e_{i+1}``
    (indices mod 3). ``L (1, 1, 1) = 0``: equal leg errors are not a synchronization error.
    """
    return 3.0 * np.eye(3) - np.ones((3, 3))


def diagonal_part(gain: np.ndarray) -> np.ndarray:
    """The diagonal partner's gain: ``diag(G)`` of a joint-space feedback gain ``G`` (3, 3).

    A law's feedback on the leg errors is ``-G_p e - G_v e_dot - G_i integral(e)``; its
    diagonal partner keeps each leg's own gain (the diagonal) and drops what couples the
    legs (SPEC 15). ``G - diagonal_part(G)`` is the inter-leg part.
    """
    gain = np.asarray(gain, dtype=float)
    if gain.shape != (3, 3):
        raise ValueError(f"a joint-space gain is (3, 3), not {gain.shape}")
    return np.diag(np.diag(gain))
