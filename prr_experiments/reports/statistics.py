"""What paired runs say, for every report (SPEC 14): the one bootstrap interval, the
probability of improvement with its interval, and the paired-ratio statistics of a condition.

Pure functions of numpy arrays and pandas frames: no files, no figures, no sentences. Which run
goes with which is :mod:`.pairing`'s; how a number is worded, :mod:`.wording`'s.

The ratio of a pair is ``|metric of A| / |metric of B|`` (:func:`.pairing.paired_ratio`);
below 1, A has the smaller error.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from prr_experiments.reports.pairing import paired_ratio

#: Confidence level of every interval.
CONFIDENCE = 0.95
#: Bootstrap resamples of every interval (scipy's default). The percentile interval's end points
#: are order statistics of the resampled statistic: at 9,999 resamples they are stable to about
#: 1 % of the interval's width, and the sweep report's dozens of intervals still take well under
#: a second (every statistic here is vectorized).
RESAMPLES = 9999
#: Seed of the bootstrap: the same data give the same interval on every machine and run.
SEED = 0
#: The bootstrap interval method of every interval. Percentile rather than BCa: BCa's
#: acceleration is a jackknife estimate, and the jackknife of a median is inconsistent (a
#: leave-one-out median takes at most two values), so BCa's correction is noise for the medians
#: reported here; the percentile interval is also invariant under monotone transforms, so the
#: interval of a ratio is the same whether ratios or log-ratios are resampled (and the
#: log-scaled forest plot is honest).
METHOD = "percentile"
#: Proportion of the ratios trimmed at each end by the interquartile mean.
IQM_TRIM = 0.25
#: Columns of :func:`ratio_summary` after the condition columns.
SUMMARY_COLUMNS = (
    "n",
    "median_ratio",
    "ci_low",
    "ci_high",
    "p_improvement",
    "p_ci_low",
    "p_ci_high",
    "iqm_ratio",
    "differs",
    "reason",
)


def bootstrap_interval(
    statistic: Callable[..., np.ndarray], samples: Sequence[np.ndarray]
) -> tuple[float, float]:
    """The 95 % paired percentile-bootstrap interval of ``statistic`` (:data:`RESAMPLES`,
    :data:`METHOD`, :data:`SEED`): the one interval of every report.

    Parameters
    ----------
    statistic : callable
        ``statistic(*samples, axis=-1)``, vectorized along ``axis`` (numpy's reductions are).
    samples : sequence of numpy.ndarray, each shape (n,)
        Paired samples: element ``i`` of each belongs to pair ``i``; pairs are resampled
        together.

    Returns
    -------
    (float, float)
        The interval's ends; NaN with fewer than two pairs. The point itself when every
        resample gives it.
    """
    if len(samples[0]) < 2:
        return math.nan, math.nan
    # scipy.stats is imported where used: 0.6-1.4 s of every report that needs no interval
    # (a value sweep's, written while the sweep's process waits to exit).
    from scipy.stats import bootstrap

    # A resample may divide by zero (a share of no benefit): NaN, as the statistic says.
    with np.errstate(divide="ignore", invalid="ignore"):
        result = bootstrap(
            tuple(samples),
            statistic,
            paired=True,
            vectorized=True,
            n_resamples=RESAMPLES,
            confidence_level=CONFIDENCE,
            method=METHOD,
            random_state=SEED,
        )
    low, high = result.confidence_interval
    return float(low), float(high)


def median_ratio(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    """Median of ``|a| / |b|`` along ``axis`` (a :func:`bootstrap_interval` statistic)."""
    return np.median(np.abs(a) / np.abs(b), axis=axis)


def surviving_fraction(adaptive: np.ndarray, matched: np.ndarray, axis: int = -1) -> np.ndarray:
    """How much of A-S's benefit over plain adaptive survives gain matching (issue 16).

    Parameters
    ----------
    adaptive, matched : numpy.ndarray, shape (..., n)
        The ratios ``|A-S| / |plain adaptive|`` and ``|A-S| / |matched adaptive|`` of the same
        A-S runs.
    axis : int
        The axis of the pairs.

    Returns
    -------
    numpy.ndarray or float
        ``(1 - median(matched)) / (1 - median(adaptive))``: 1, all of it is the
        synchronization; 0, all of it is the larger velocity gain; NaN with no benefit at all.
    """
    benefit = 1.0 - np.median(adaptive, axis=axis)
    left = 1.0 - np.median(matched, axis=axis)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(benefit != 0, left / np.where(benefit != 0, benefit, 1.0), math.nan)


def wilson_interval(successes: float, n: int) -> tuple[float, float]:
    """Wilson score interval (:data:`CONFIDENCE`) of a proportion ``successes / n``.

    Parameters
    ----------
    successes : float
        Number of successes (may be a half-integer when ties count half).
    n : int
        Number of trials, at least 1.

    Returns
    -------
    (float, float)
        The interval's ends, inside [0, 1].
    """
    if n < 1:
        raise ValueError(f"n = {n} is not allowed: at least 1 trial")
    from scipy.stats import norm  # where used: see bootstrap_interval

    z = float(norm.ppf(0.5 + CONFIDENCE / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def probability_of_improvement(ratios: np.ndarray) -> float:
    """Fraction of the ratios below 1, ratios equal to 1 counted half (so that two identical
    controllers score 0.5).

    Parameters
    ----------
    ratios : numpy.ndarray, shape (n,)
        Paired ratios ``|a| / |b|``, n >= 1.

    Returns
    -------
    float
        In [0, 1].
    """
    ratios = np.asarray(ratios, dtype=float)
    return float((np.sum(ratios < 1.0) + 0.5 * np.sum(ratios == 1.0)) / ratios.size)


def improvement(ratios: np.ndarray) -> tuple[float, float, float]:
    """The probability of improvement and its interval: the one such interval of every report.

    Parameters
    ----------
    ratios : numpy.ndarray, shape (n,)
        Paired ratios, n >= 1.

    Returns
    -------
    (float, float, float)
        :func:`probability_of_improvement` and its :func:`wilson_interval` (unlike a bootstrap,
        not collapsed to a point when every pair improves).
    """
    p = probability_of_improvement(ratios)
    return (p, *wilson_interval(p * len(ratios), len(ratios)))


@dataclass(frozen=True)
class RatioStatistics:
    """The paired ratios of one condition (all fields are NaN-safe floats).

    Parameters
    ----------
    n : int
        Number of pairs.
    median_ratio : float
        Median of ``|a| / |b|``; NaN when it is undefined (see ``reason``).
    ci_low, ci_high : float
        Its :func:`bootstrap_interval` (pairs resampled jointly); NaN when there is nothing to
        resample (n < 2, all ratios equal) or the ratio is undefined.
    p_improvement, p_ci_low, p_ci_high : float
        :func:`improvement`: ``P(|a| < |b|)``, ties counted half, and its Wilson interval.
    iqm_ratio : float
        Interquartile mean of the ratios (``scipy.stats.trim_mean(ratios, 0.25)``).
    differs : bool
        True only when the interval of the median excludes 1.
    reason : str
        Empty, or why some of the above are NaN.
    """

    n: int
    median_ratio: float
    ci_low: float
    ci_high: float
    p_improvement: float
    p_ci_low: float
    p_ci_high: float
    iqm_ratio: float
    differs: bool
    reason: str


def _undefined(n: int, reason: str, ratios: np.ndarray | None = None) -> RatioStatistics:
    nan = math.nan
    if ratios is None:
        return RatioStatistics(n, nan, nan, nan, nan, nan, nan, nan, False, reason)
    value = float(ratios[0])
    return RatioStatistics(n, value, nan, nan, *improvement(ratios), value, False, reason)


def ratio_statistics(a: np.ndarray, b: np.ndarray) -> RatioStatistics:
    """The paired-ratio statistics of one condition.

    Parameters
    ----------
    a, b : numpy.ndarray, shape (n,)
        The metric of controller A and of controller B, pair ``i`` being ``(a[i], b[i])``
        (same condition, same seeds). Magnitudes are compared (signs are dropped).

    Returns
    -------
    RatioStatistics
        With NaNs and a reason when: n < 2 (no interval); a metric is not finite, or B's is 0
        (the ratio is undefined); every ratio is equal (nothing to resample: a deterministic
        condition is one sample however many replicates it has).

    Raises
    ------
    ValueError
        If ``a`` and ``b`` are not 1-D arrays of the same length.
    """
    a = np.abs(np.asarray(a, dtype=float))
    b = np.abs(np.asarray(b, dtype=float))
    if a.ndim != 1 or a.shape != b.shape:
        raise ValueError(
            f"a and b must be 1-D arrays of the same length (pairs), not shapes {a.shape} and "
            f"{b.shape}"
        )
    n = int(a.size)
    if n == 0:
        return _undefined(0, "no pairs")
    bad = ~(np.isfinite(a) & np.isfinite(b))
    if bad.any():
        return _undefined(n, f"{int(bad.sum())} of {n} pairs have a metric that is not finite")
    zero = b == 0.0
    if zero.any():
        return _undefined(
            n, f"{int(zero.sum())} of {n} pairs have a zero metric for B: the ratio is undefined"
        )
    ratios = paired_ratio(a, b)
    if n < 2:
        return _undefined(n, "one pair: no interval", ratios)
    if np.all(ratios == ratios[0]):
        return _undefined(n, f"all {n} ratios equal {ratios[0]:.6g}: no spread to resample", ratios)
    # The ratios as one sample: the same resampled indices as resampling (a, b) together (one
    # seed, one draw of n indices per resample), so the same interval, without dividing again
    # in every resample.
    low, high = bootstrap_interval(np.median, (ratios,))
    from scipy.stats import trim_mean  # where used: see bootstrap_interval

    return RatioStatistics(
        n,
        float(np.median(ratios)),
        low,
        high,
        *improvement(ratios),
        iqm_ratio=float(trim_mean(ratios, IQM_TRIM)),
        differs=bool(high < 1.0 or low > 1.0),
        reason="",
    )


def ratio_summary(pairs: pd.DataFrame, metric: str, condition: Sequence[str]) -> pd.DataFrame:
    """:func:`ratio_statistics` of ``metric`` for each condition of ``pairs``.

    Parameters
    ----------
    pairs : pandas.DataFrame
        :attr:`.pairing.PairedReplicates.pairs` (columns ``<metric>_a`` and ``<metric>_b``).
    metric : str
        The metric compared.
    condition : sequence of str
        The condition columns; each distinct combination is one row, in order of first
        appearance in ``pairs``.

    Returns
    -------
    pandas.DataFrame
        The condition columns, then :data:`SUMMARY_COLUMNS`.
    """
    columns = [f"{metric}_a", f"{metric}_b"]
    missing = [c for c in [*condition, *columns] if c not in pairs]
    if missing:
        raise ValueError(f"the pairs lack the columns {missing}; they have {list(pairs.columns)}")
    rows = []
    groups = (
        pairs.groupby(list(condition), sort=False, dropna=False) if condition else [((), pairs)]
    )
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        stats = ratio_statistics(group[columns[0]].to_numpy(), group[columns[1]].to_numpy())
        row = dict(zip(condition, key, strict=True))
        row.update({name: getattr(stats, name) for name in SUMMARY_COLUMNS})
        rows.append(row)
    return pd.DataFrame(rows, columns=[*condition, *SUMMARY_COLUMNS])
