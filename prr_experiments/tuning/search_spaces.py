"""The ranges ``prr-tune`` searches for each controller's gains, the sampled-data bound that
keeps its trials off unstable gains, and whether a tuned gain ended at the edge of its range.

Shared by ``prr-tune`` and the sweep report; it imports nothing but the standard library, so
``prr-report`` can flag tuned gains without importing Optuna.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from typing import Literal, NamedTuple

from prr_experiments.control.sampled_limit import TUNING_MARGIN, velocity_gain, zoh_ratios

#: Log-uniform search ranges ``(low, high)`` of each controller's gains (SI units).
SEARCH_SPACES: dict[str, dict[str, tuple[float, float]]] = {
    # K_e up to 1e10 and Gamma down to 1e-5: tuned on robustness_train with 1e8 and 1e-3, A-S
    # ended at both edges (K_e 8.6e7, Gamma 1.2e-3), plain adaptive's K_e at 8.0e7.
    "as": {
        "K_r": (1.0, 1e6),
        "K_e": (1.0, 1e10),
        "Gamma": (1e-5, 10.0),
        "Lambda": (1e-2, 1e4),
        "K_C": (0.1, 10.0),
    },
    "adaptive": {"K_r": (1.0, 1e6), "K_e": (1.0, 1e10), "Lambda": (1e-2, 1e4)},
    "pd": {"K_p": (1e3, 1e10), "K_d": (10.0, 1e6)},
}

#: The order ``prr-tune`` samples the gains in: each one's upper bound is capped by the
#: sampled-data limit given those before it and the lower bounds of those after it, so Gamma,
#: which multiplies the others in the velocity gain, comes last.
SAMPLING_ORDER: dict[str, tuple[str, ...]] = {
    "as": ("Lambda", "K_C", "K_r", "K_e", "Gamma"),
    "adaptive": ("Lambda", "K_r", "K_e"),
    "pd": ("K_p", "K_d"),
}

#: A tuned gain within this factor of a bound is "at the edge": a wider range might do better.
EDGE_FACTOR = 1.25


class SampledDataBound(NamedTuple):
    """What the sampled-data limit of one tuned condition depends on (``docs/controllers.md``).

    Parameters
    ----------
    period : float
        The control period ``T`` (s).
    mass : float
        The reflected mass of the lightest joint-space mode along the reference ``m`` (kg).
    """

    period: float
    mass: float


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


def velocity_ratio(controller: str, gains: dict[str, float], period: float, mass: float) -> float:
    """The velocity ratio of :func:`prr_experiments.control.sampled_limit.zoh_ratios` (stable
    below 1) of ``controller``'s ``gains`` (PD: ``K_d`` is the velocity gain, no model term)."""
    if controller == "pd":
        return zoh_ratios(gains["K_d"], gains["K_p"], 0.0, period, mass)[0]
    gamma = gains.get("Gamma", 0.0)
    damping = velocity_gain(gains["K_r"], gains["K_e"], gamma, gains["Lambda"], gains.get("K_C", 1))
    return zoh_ratios(damping, 0.0, gains["Lambda"], period, mass)[0]


def worst_velocity_ratio(
    controller: str, gains: dict[str, float], bounds: Sequence[SampledDataBound]
) -> float:
    """The largest :func:`velocity_ratio` of ``gains`` over the conditions' ``bounds``: below
    1, the limit that bites first (``a < 2``) holds on every condition."""
    return max(velocity_ratio(controller, gains, period, mass) for period, mass in bounds)


def _capped_high(
    controller: str, name: str, sampled: dict, bounds: Sequence[SampledDataBound]
) -> float:
    """The largest value of gain ``name`` (within its range) whose velocity ratio on every
    condition, with the gains ``sampled`` so far and the lower bounds of the rest, is at most
    the tuning margin.

    The velocity gain grows with every gain, so the ratio is monotone and bisection (in log
    space) finds the bound; the earlier gains' caps keep it at or above the lower bound.
    """
    space = SEARCH_SPACES[controller]
    low, high = space[name]
    trial = {gain: gain_range[0] for gain, gain_range in space.items()} | sampled

    def ratio(value: float) -> float:
        return worst_velocity_ratio(controller, trial | {name: value}, bounds)

    if ratio(high) <= TUNING_MARGIN or ratio(low) > TUNING_MARGIN:
        return high if ratio(high) <= TUNING_MARGIN else low
    below, above = math.log(low), math.log(high)
    for _ in range(60):
        middle = 0.5 * (below + above)
        below, above = (
            (middle, above) if ratio(math.exp(middle)) <= TUNING_MARGIN else (below, middle)
        )
    # exp(log(low)) can round below low.
    return min(high, max(low, math.exp(below)))


def suggest_gains(
    controller: str,
    suggest: Callable[[str, float, float], float],
    bounds: Sequence[SampledDataBound] = (),
) -> dict[str, float]:
    """Sample one trial's gains, each by ``suggest(name, low, high)`` (Optuna's
    ``trial.suggest_float(name, low, high, log=True)`` in ``prr-tune``).

    With ``bounds`` (one :class:`SampledDataBound` per tuned condition), every gain's upper
    bound is capped in :data:`SAMPLING_ORDER` so that the trial stays within
    :data:`~prr_experiments.control.sampled_limit.TUNING_MARGIN` of the sampled-data limit
    (``docs/controllers.md``) on every condition: no trial is spent on gains that diverge
    under the zero-order hold. Without, the ranges are :data:`SEARCH_SPACES`'. Returns the
    gains in :data:`SEARCH_SPACES` order.
    """
    gains: dict[str, float] = {}
    for name in SAMPLING_ORDER[controller]:
        low, high = SEARCH_SPACES[controller][name]
        if bounds:
            high = _capped_high(controller, name, gains, bounds)
        gains[name] = suggest(name, low, high)
    return {name: gains[name] for name in SEARCH_SPACES[controller]}
