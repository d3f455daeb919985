"""What a study says across its conditions (SPEC 16): the stratified two-level bootstrap of the
interquartile mean (IQM) of the log paired ratio and of the probability of improvement, after
rliable's recipe (Agarwal et al., "Deep RL at the edge of the statistical precipice", 2021).

A study draws a different robot for every replicate of a condition, the same robot for every
arm; a pair is one robot of one condition under two arms. The overall answer of a comparison is
over all pairs of all conditions: ``exp(IQM(log ratio))``, "the typical ratio", and
``P(ratio < 1)`` (ties counted half). Their 95 % intervals resample the conditions with
replacement and then, within each chosen condition, its robots with replacement, so that an
interval bounds both which robots were drawn and which conditions were chosen. scipy's
:func:`scipy.stats.bootstrap` resamples one level only, so the two levels are drawn here with
numpy; the interval is the same percentile interval (:data:`.statistics.METHOD`), with the same
confidence, resample count and seed (:mod:`.statistics`). Pure numpy: no files, no frames.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import trim_mean

from prr_experiments.reports.statistics import CONFIDENCE, IQM_TRIM, RESAMPLES, SEED

#: Resamples drawn at once: bounds the memory of a study of 24 conditions x 50 robots to about
#: 100 MB per array.
CHUNK = 1000


def iqm(values: np.ndarray) -> float:
    """Interquartile mean: the mean of the middle half, :data:`.statistics.IQM_TRIM` cut at each
    end (``scipy.stats.trim_mean``, which cuts ``int(0.25 n)`` values at each end).

    Parameters
    ----------
    values : numpy.ndarray, shape (n,)
        n >= 1.
    """
    return float(trim_mean(np.asarray(values, dtype=float), IQM_TRIM))


def _iqm_rows(sorted_rows: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """The IQM of each row of ``sorted_rows`` (B, m), ascending with NaN padding after its first
    ``counts[b]`` values, cut as :func:`iqm` cuts."""
    cut = np.floor(IQM_TRIM * counts).astype(np.int64)
    cumulative = np.concatenate(
        [np.zeros((len(counts), 1)), np.cumsum(np.nan_to_num(sorted_rows), axis=1)], axis=1
    )
    rows = np.arange(len(counts))
    kept = np.take_along_axis(cumulative, (counts - cut)[:, None], 1)[rows, 0]
    dropped = np.take_along_axis(cumulative, cut[:, None], 1)[rows, 0]
    return (kept - dropped) / (counts - 2 * cut)


def _improvement(log_ratios: np.ndarray, present: np.ndarray) -> np.ndarray:
    """Per row of ``log_ratios`` (..., m), the share of its ``present`` values below 0 (a ratio
    below 1), ties at 0 counted half. NaN padding compares False: it is neither."""
    below = np.sum(log_ratios < 0.0, axis=-1)
    return (below + 0.5 * np.sum(log_ratios == 0.0, axis=-1)) / present


@dataclass(frozen=True)
class OverallStatistics:
    """The overall answer of one comparison over the conditions and robots of a study.

    Parameters
    ----------
    conditions, pairs : int
        Conditions with at least one defined pair, and the pairs over all of them.
    typical_ratio, low, high : float
        ``exp(IQM(log ratio))`` over all pairs and its 95 % two-level bootstrap interval.
    p_improvement, p_low, p_high : float
        ``P(ratio < 1)``, ties counted half, over all pairs, and its interval.
    """

    conditions: int
    pairs: int
    typical_ratio: float
    low: float
    high: float
    p_improvement: float
    p_low: float
    p_high: float

    @property
    def differs(self) -> bool:
        """True only when the interval of the typical ratio excludes 1."""
        return bool(self.high < 1.0 or self.low > 1.0)


def _padded(log_ratios: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """The conditions' finite log ratios as rows of a NaN-padded (C, n_max) array, and their
    counts (C,); conditions without one are dropped."""
    kept = [values[np.isfinite(values)] for values in map(np.asarray, log_ratios)]
    kept = [values for values in kept if values.size]
    counts = np.array([values.size for values in kept], dtype=np.int64)
    table = np.full((len(kept), counts.max(initial=0)), np.nan)
    for row, values in enumerate(kept):
        table[row, : values.size] = values
    return table, counts


def _resampled(
    table: np.ndarray, counts: np.ndarray, size: int, rng: np.random.Generator, conditions: bool
) -> np.ndarray:
    """``size`` resampled studies (size, C * n_max), NaN-padded: conditions drawn with
    replacement when ``conditions`` (else each kept once), then ``counts[c]`` robots with
    replacement within each."""
    n_conditions, width = table.shape
    if conditions:
        chosen = rng.integers(0, n_conditions, size=(size, n_conditions))
    else:
        chosen = np.broadcast_to(np.arange(n_conditions), (size, n_conditions))
    chosen_counts = counts[chosen]
    robots = np.floor(rng.random((size, n_conditions, width)) * chosen_counts[..., None])
    robots = robots.astype(np.int64)
    values = table[chosen[..., None], robots]
    # A condition with fewer robots than the widest keeps only its own count of draws.
    values[np.arange(width) >= chosen_counts[..., None]] = np.nan
    return values.reshape(size, -1)


def _percentile_interval(statistics: np.ndarray) -> tuple[float, float]:
    tail = 100 * (1 - CONFIDENCE) / 2
    low, high = np.percentile(statistics, [tail, 100 - tail])
    return float(low), float(high)


def overall_statistics(
    log_ratios: Sequence[np.ndarray],
    resample_conditions: bool = True,
    resamples: int = RESAMPLES,
    seed: int = SEED,
) -> OverallStatistics:
    """The typical ratio and the probability of improvement of a comparison, with their
    intervals, from each condition's log paired ratios.

    Parameters
    ----------
    log_ratios : sequence of numpy.ndarray, each shape (n_c,)
        Per condition, ``log(|a| / |b|)`` of its pairs (one per robot); values that are not
        finite (an undefined ratio) are left out.
    resample_conditions : bool
        True: the two-level bootstrap (conditions, then robots within each). False: robots
        within each condition only, the conditions fixed (rliable's stratified bootstrap), whose
        interval ignores how much the conditions differ.
    resamples, seed : int
        Bootstrap resamples and the seed of their generator.

    Returns
    -------
    OverallStatistics
        NaN everywhere (0 conditions, 0 pairs) without a defined pair; intervals of zero width
        when every ratio is the same.
    """
    table, counts = _padded(log_ratios)
    if not counts.size:
        return OverallStatistics(0, 0, *([math.nan] * 6))
    pooled = table[np.isfinite(table)]
    rng = np.random.default_rng(seed)
    typical, improved = [], []
    for start in range(0, resamples, CHUNK):
        values = _resampled(table, counts, min(CHUNK, resamples - start), rng, resample_conditions)
        present = np.sum(~np.isnan(values), axis=1)
        typical.append(_iqm_rows(np.sort(values, axis=1), present))
        improved.append(_improvement(values, present))
    low, high = _percentile_interval(np.exp(np.concatenate(typical)))
    p_low, p_high = _percentile_interval(np.concatenate(improved))
    return OverallStatistics(
        conditions=int(counts.size),
        pairs=int(pooled.size),
        typical_ratio=math.exp(iqm(pooled)),
        low=low,
        high=high,
        p_improvement=float(_improvement(pooled, pooled.size)),
        p_low=p_low,
        p_high=p_high,
    )
