"""The ranges ``prr-tune`` searches for each controller's gains, the order it draws them in
(each capped by the sampled-data limit, :mod:`.sampled_cap`), and whether a tuned gain ended at
the edge of its range.

Shared by ``prr-tune`` and the sweep report; it imports nothing but the standard library, so
``prr-report`` can flag tuned gains without importing Optuna. :data:`SEARCH_SPACES` is the one
list of what can be tuned: ``prr-tune --controller`` offers its keys.
"""

from __future__ import annotations

import math
from typing import Literal

# K_e up to 1e10 and Gamma down to 1e-5: tuned on robustness_train with 1e8 and 1e-3, A-S
# ended at both edges (K_e 8.6e7, Gamma 1.2e-3), plain adaptive's K_e at 8.0e7.
_AS = {
    "K_r": (1.0, 1e6),
    "K_e": (1.0, 1e10),
    "Gamma": (1e-5, 10.0),
    "Lambda": (1e-2, 1e4),
    "K_C": (0.1, 10.0),
}
_ADAPTIVE = {"K_r": (1.0, 1e6), "K_e": (1.0, 1e10), "Lambda": (1e-2, 1e4)}
# beta (1/s) weighs the integral of L e as Lambda weighs e; K_c and K_cd are a position and a
# velocity gain in task space, ranged as PD's and K_r.
_CROSS_COUPLED = _ADAPTIVE | {"beta": (1e-2, 1e4)}
_CONTOURING = _ADAPTIVE | {"K_c": (1.0, 1e10), "K_cd": (1.0, 1e6)}

#: Log-uniform search ranges ``(low, high)`` of each controller's gains (SI units); a law's
#: diagonal partner (SPEC 15) is searched over its law's gains (``adaptive_matched`` is the
#: partner of ``as``).
SEARCH_SPACES: dict[str, dict[str, tuple[float, float]]] = {
    "as": _AS,
    "as_diagonal": _AS,
    "adaptive_matched": _AS,
    "adaptive": _ADAPTIVE,
    "pd": {"K_p": (1e3, 1e10), "K_d": (10.0, 1e6)},
    "cross_coupled": _CROSS_COUPLED,
    "cross_coupled_diagonal": _CROSS_COUPLED,
    "contouring": _CONTOURING,
    "contouring_diagonal": _CONTOURING,
}

_AS_ORDER = ("Lambda", "K_C", "K_r", "K_e", "Gamma")
_ADAPTIVE_ORDER = ("Lambda", "K_r", "K_e")
#: The order ``prr-tune`` samples the gains in: each one's upper bound is capped by the
#: sampled-data limit given those before it and the lower bounds of those after it, so the
#: gains that multiply others in the velocity feedback (Gamma; beta in the model term's
#: velocity part; K_cd) come last.
SAMPLING_ORDER: dict[str, tuple[str, ...]] = {
    "as": _AS_ORDER,
    "as_diagonal": _AS_ORDER,
    "adaptive_matched": _AS_ORDER,
    "adaptive": _ADAPTIVE_ORDER,
    "pd": ("K_p", "K_d"),
    "cross_coupled": (*_ADAPTIVE_ORDER, "beta"),
    "cross_coupled_diagonal": (*_ADAPTIVE_ORDER, "beta"),
    "contouring": (*_ADAPTIVE_ORDER, "K_c", "K_cd"),
    "contouring_diagonal": (*_ADAPTIVE_ORDER, "K_c", "K_cd"),
}

#: Composed laws searched on one base only: their space holds that base's gains.
SEARCHED_BASE = {"contouring": "adaptive", "contouring_diagonal": "adaptive"}

#: A tuned gain within this factor of a bound is "at the edge": a wider range might do better.
EDGE_FACTOR = 1.25


def edge_of_range(controller: str, gain: str, value: float) -> Literal["low", "high"] | None:
    """Which bound of its search range a tuned gain is close to, if any.

    Parameters
    ----------
    controller : str
        Controller name (a key of :data:`SEARCH_SPACES`).
    gain : str
        Gain name (a key of ``SEARCH_SPACES[controller]``).
    value : float
        The tuned value.

    Returns
    -------
    {"low", "high"} or None
        ``"low"`` if ``value`` is below ``EDGE_FACTOR`` times the lower bound, ``"high"`` if it
        is above the upper bound divided by ``EDGE_FACTOR``, None otherwise or when the gain
        has no search range.
    """
    low, high = SEARCH_SPACES.get(controller, {}).get(gain, (0.0, math.inf))
    if value < EDGE_FACTOR * low:
        return "low"
    if value > high / EDGE_FACTOR:
        return "high"
    return None


def edges(controller: str, gains: dict[str, float]) -> dict[str, str]:
    """The gains at an edge of their search range: gain -> ``"low"`` or ``"high"``
    (:func:`edge_of_range`)."""
    flagged = {gain: edge_of_range(controller, gain, value) for gain, value in gains.items()}
    return {gain: edge for gain, edge in flagged.items() if edge is not None}
