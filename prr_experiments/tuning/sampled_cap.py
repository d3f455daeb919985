"""The sampled-data cap of ``prr-tune``: each trial's gains are drawn so that, on every tuned
condition, the loop keeps ``TUNING_MARGIN`` of its numerical limit (``docs/controllers.md``,
"In prr-tune").

The limit is the one that tuning runs into: the upper end of the loop's stable feedback scales
(:func:`~prr_experiments.control.sampled_stability.limit_ratio`, 1 at the limit, for any law
that registers its linearized feedback), usually where a pole of the loop's one-period map
reaches ``z = -1``, at each condition's worst pose. It grows with every gain, so each gain's
upper bound can be capped in the order of
:data:`~.search_spaces.SAMPLING_ORDER`: the largest value whose ratio, with the gains drawn
before it and the lower bounds of those after it, is at most the margin on every condition.
For one leg of mass ``m`` the ratio is the velocity ratio ``(K_v / m + Lambda) T / 2`` of
:func:`~prr_experiments.control.sampled_limit.zoh_ratios`, the cap of issue 22.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from prr_experiments.control.linear_feedback import LinearFeedback, OperatingPoint, linearize
from prr_experiments.control.sampled_limit import TUNING_MARGIN
from prr_experiments.control.sampled_stability import limit_ratio, nyquist_ratio
from prr_experiments.tuning.search_spaces import SAMPLING_ORDER, SEARCH_SPACES

#: Where the cap of one gain is sought, in ``log(gain)``: far below the gains' resolution
#: (Optuna's log-uniform draws resolve about 1e-16 relative; a cap 1e-10 off moves the ratio
#: 1e-10, which the margin's own 10 % dwarfs).
LOG_TOLERANCE = 1e-10


class ConditionBound(NamedTuple):
    """What caps the gains on one tuned condition.

    Parameters
    ----------
    settings : mapping
        The tuned controller's keys as the condition composes them (its documented gains and
        its options), which a trial's gains replace.
    point : OperatingPoint
        The condition's worst pose (:func:`condition_bound`).
    """

    settings: Mapping[str, object]
    point: OperatingPoint


def condition_bound(
    controller: str, settings: Mapping[str, object], points: Sequence[OperatingPoint]
) -> ConditionBound:
    """The bound of one condition: its pose of the largest limit ratio for ``controller``
    at ``settings`` among ``points`` (for the diagonal gains of PD and the A-S family, where
    the joint-space inertia's lightest mode is lightest).

    Raises
    ------
    ValueError
        If ``controller`` has no linearized feedback, or the settings are not allowed.
    """
    ratios = [limit_ratio(point, linearize(controller, settings, point)) for point in points]
    return ConditionBound(dict(settings), points[int(np.argmax(ratios))])


def trial_ratio(
    controller: str,
    gains: Mapping[str, float],
    bounds: Sequence[ConditionBound],
    ratio: Callable[[OperatingPoint, LinearFeedback], float] = limit_ratio,
) -> float:
    """The largest limit ratio of ``controller`` with ``gains`` over the conditions'
    ``bounds``: at most :data:`TUNING_MARGIN` for every trial ``prr-tune`` draws (``ratio``:
    :func:`~prr_experiments.control.sampled_stability.nyquist_ratio` for its closed-form
    lower bound)."""
    return max(
        ratio(bound.point, linearize(controller, {**bound.settings, **gains}, bound.point))
        for bound in bounds
    )


def distinct(bounds: Sequence[ConditionBound]) -> list[ConditionBound]:
    """``bounds`` without repeats (conditions that differ only in what the plant meets, not
    in the pose, the period, the inertias or the settings, cap the gains alike)."""
    seen: dict[tuple, ConditionBound] = {}
    for bound in bounds:
        arrays = tuple(np.asarray(field).tobytes() for field in bound.point)
        seen.setdefault((repr(sorted(bound.settings.items())), arrays), bound)
    return list(seen.values())


def _largest_within(ratio: Callable[[float], float], low: float, high: float) -> float:
    """The largest value in ``[low, high]`` whose ``ratio`` is at most the margin (``low``
    when even that is past it), the ratio growing with the value."""

    def excess(log_value: float) -> float:
        return ratio(math.exp(log_value)) - TUNING_MARGIN

    if excess(math.log(high)) <= 0.0:
        return high
    if excess(math.log(low)) > 0.0:
        return low
    root = brentq(excess, math.log(low), math.log(high), xtol=LOG_TOLERANCE)
    # exp(log(low)) can round below low.
    return min(high, max(low, math.exp(root)))


def _capped_high(
    controller: str, name: str, sampled: dict, bounds: Sequence[ConditionBound]
) -> float:
    """The largest value of gain ``name`` in its range whose :func:`trial_ratio`, with the
    gains ``sampled`` so far and the lower bounds of the rest, is at most the margin (the
    lower bound when even that is past it: the earlier caps keep it from being so).

    The limit ratio is at least the Nyquist ratio, so the Nyquist ratio's cap (closed form, a
    fifth of the cost) bounds it; it is the cap when the limit there is the Nyquist scale, as
    it is for every law without a lagged force. Otherwise the limit ratio's own cap below it.
    """
    space = SEARCH_SPACES[controller]
    low, high = space[name]
    trial = {gain: gain_range[0] for gain, gain_range in space.items()} | sampled

    def ratio(value: float, of=limit_ratio) -> float:
        return trial_ratio(controller, trial | {name: value}, bounds, of)

    cap = _largest_within(lambda value: ratio(value, nyquist_ratio), low, high)
    if cap == low or ratio(cap) <= max(TUNING_MARGIN, ratio(cap, nyquist_ratio)):
        return cap
    return _largest_within(ratio, low, cap)


def suggest_gains(
    controller: str,
    suggest: Callable[[str, float, float], float],
    bounds: Sequence[ConditionBound] = (),
) -> dict[str, float]:
    """Sample one trial's gains, each by ``suggest(name, low, high)`` (Optuna's
    ``trial.suggest_float(name, low, high, log=True)`` in ``prr-tune``).

    With ``bounds`` (one :class:`ConditionBound` per tuned condition), every gain's upper
    bound is capped in :data:`~.search_spaces.SAMPLING_ORDER` so that the trial stays within
    :data:`TUNING_MARGIN` of the sampled-data limit on every condition: no trial is spent on
    gains that diverge under the zero-order hold. Without, the ranges are
    :data:`~.search_spaces.SEARCH_SPACES`'. Returns the gains in ``SEARCH_SPACES`` order.
    """
    bounds = distinct(bounds)
    gains: dict[str, float] = {}
    for name in SAMPLING_ORDER[controller]:
        low, high = SEARCH_SPACES[controller][name]
        if bounds:
            high = _capped_high(controller, name, gains, bounds)
        gains[name] = suggest(name, low, high)
    return {name: gains[name] for name in SEARCH_SPACES[controller]}


def capped_ranges(
    controller: str, bounds: Sequence[ConditionBound]
) -> dict[str, tuple[float, float]]:
    """Each gain's range as the cap leaves it at its widest: ``(low, cap)``, the cap with
    every other gain at its lower bound (the ratio grows with every gain, so no trial of
    :func:`suggest_gains` draws a gain above it). In :data:`~.search_spaces.SEARCH_SPACES`
    order; without ``bounds``, the search ranges."""
    bounds = distinct(bounds)
    ranges = {}
    for name, (low, high) in SEARCH_SPACES[controller].items():
        ranges[name] = (low, _capped_high(controller, name, {}, bounds) if bounds else high)
    return ranges
