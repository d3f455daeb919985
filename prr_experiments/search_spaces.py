"""The ranges ``prr-tune`` searches for each controller's gains, and whether a tuned gain ended
at the edge of its range.

Shared by ``prr-tune`` and the sweep report; it imports nothing but the standard library, so
``prr-report`` can flag tuned gains without importing Optuna.
"""

from __future__ import annotations

import math
from typing import Literal

#: Log-uniform search ranges ``(low, high)`` of each controller's gains (SI units).
SEARCH_SPACES: dict[str, dict[str, tuple[float, float]]] = {
    "as": {
        "K_r": (1.0, 1e6),
        "K_e": (1.0, 1e8),
        "Gamma": (1e-3, 10.0),
        "Lambda": (1e-2, 1e4),
        "K_C": (0.1, 10.0),
    },
    "adaptive": {"K_r": (1.0, 1e6), "K_e": (1.0, 1e8), "Lambda": (1e-2, 1e4)},
    "pd": {"K_p": (1e3, 1e10), "K_d": (10.0, 1e6)},
}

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
