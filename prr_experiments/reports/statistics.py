"""Paired comparisons of two controllers (SPEC 14): which replicate of controller A goes with
which replicate of controller B, and, per condition, the median paired ratio with its 95 %
bootstrap interval, the probability of improvement, the interquartile mean.

Pure functions of pandas frames and numpy arrays: no files (the per-replicate rows are read by
:mod:`prr_experiments.reports.replicates`), no figures, no sentences.

The ratio of a pair is ``|metric of A| / |metric of B|`` (magnitudes: the signed maxima of
:mod:`prr_experiments.metrics` are errors of either sign); below 1, A has the smaller error.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.stats import bootstrap, norm, trim_mean

#: Confidence level of every interval.
CONFIDENCE = 0.95
#: Bootstrap resamples (scipy's default): the percentile interval's end points are order
#: statistics of the resampled medians, stable to about 1 % of the interval at this count.
RESAMPLES = 9999
#: Seed of the bootstrap: the same data give the same interval on every machine and run.
SEED = 0
#: The bootstrap interval method. Percentile rather than BCa: BCa's acceleration is a jackknife
#: estimate, and the jackknife of a median is inconsistent (a leave-one-out median takes at
#: most two values), so BCa's correction is noise for this statistic; the percentile interval
#: is also invariant under the log transform, so the interval of a ratio is the same whether
#: ratios or log-ratios are resampled (and the log-scaled forest plot is honest).
METHOD = "percentile"
#: Proportion of the ratios trimmed at each end by the interquartile mean.
IQM_TRIM = 0.25
#: The replicate key of the rows :mod:`prr_experiments.reports.replicates` reads.
REPLICATE = "replicate"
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


class PairingError(ValueError):
    """The rows of the two controllers do not pair one to one."""


@dataclass(frozen=True)
class PairedReplicates:
    """What :func:`pair_replicates` made of two controllers' rows.

    Parameters
    ----------
    pairs : pandas.DataFrame
        One row per pair whose two replicates completed: the key columns, ``run_a``,
        ``run_b`` (run directories, if the rows have ``run_dir``) and ``<metric>_a``,
        ``<metric>_b`` for each metric.
    excluded : pandas.DataFrame
        One row per pair where a replicate did not complete: the key columns, ``status_a``,
        ``status_b`` and ``reason`` (which side failed and why). Nothing is dropped silently.
    """

    pairs: pd.DataFrame
    excluded: pd.DataFrame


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
        95 % percentile-bootstrap interval of the median (pairs resampled jointly); NaN when
        there is nothing to resample (n < 2, all ratios equal) or the ratio is undefined.
    p_improvement : float
        ``P(|a| < |b|)``, the fraction of pairs where A has the smaller error, ties counted
        half (so that two identical controllers score 0.5).
    p_ci_low, p_ci_high : float
        Its 95 % Wilson score interval (unlike a bootstrap, not collapsed to a point when every
        pair improves).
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


def _median_of_ratios(a: np.ndarray, b: np.ndarray, axis: int = -1) -> np.ndarray:
    return np.median(a / b, axis=axis)


def wilson_interval(
    successes: float, n: int, confidence: float = CONFIDENCE
) -> tuple[float, float]:
    """Wilson score interval of a proportion ``successes / n``.

    Parameters
    ----------
    successes : float
        Number of successes (may be a half-integer when ties count half).
    n : int
        Number of trials, at least 1.
    confidence : float
        Confidence level in (0, 1).

    Returns
    -------
    (float, float)
        The interval's ends, inside [0, 1].
    """
    if n < 1:
        raise ValueError(f"n = {n} is not allowed: at least 1 trial")
    z = float(norm.ppf(0.5 + confidence / 2))
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z / (1 + z * z / n) * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n))
    return max(0.0, centre - half), min(1.0, centre + half)


def probability_of_improvement(ratios: np.ndarray) -> float:
    """Fraction of the ratios below 1, ratios equal to 1 counted half.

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


def _undefined(n: int, reason: str, ratios: np.ndarray | None = None) -> RatioStatistics:
    nan = math.nan
    if ratios is None:
        return RatioStatistics(n, nan, nan, nan, nan, nan, nan, nan, False, reason)
    p = probability_of_improvement(ratios)
    p_low, p_high = wilson_interval(p * ratios.size, ratios.size)
    value = float(ratios[0])
    return RatioStatistics(n, value, nan, nan, p, p_low, p_high, value, False, reason)


def ratio_statistics(
    a: np.ndarray,
    b: np.ndarray,
    confidence: float = CONFIDENCE,
    n_resamples: int = RESAMPLES,
    seed: int = SEED,
) -> RatioStatistics:
    """The paired-ratio statistics of one condition.

    Parameters
    ----------
    a, b : numpy.ndarray, shape (n,)
        The metric of controller A and of controller B, pair ``i`` being ``(a[i], b[i])``
        (same condition, same seeds). Magnitudes are compared (signs are dropped).
    confidence : float
        Confidence level of the intervals.
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap (fixed: the same data always give the same interval).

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
    ratios = a / b
    if n < 2:
        return _undefined(n, "one pair: no interval", ratios)
    if np.all(ratios == ratios[0]):
        return _undefined(n, f"all {n} ratios equal {ratios[0]:.6g}: no spread to resample", ratios)
    result = bootstrap(
        (a, b),
        _median_of_ratios,
        paired=True,
        vectorized=True,
        n_resamples=n_resamples,
        confidence_level=confidence,
        method=METHOD,
        random_state=seed,
    )
    low, high = (float(end) for end in result.confidence_interval)
    p = probability_of_improvement(ratios)
    p_low, p_high = wilson_interval(p * n, n, confidence)
    return RatioStatistics(
        n=n,
        median_ratio=float(np.median(ratios)),
        ci_low=low,
        ci_high=high,
        p_improvement=p,
        p_ci_low=p_low,
        p_ci_high=p_high,
        iqm_ratio=float(trim_mean(ratios, IQM_TRIM)),
        differs=bool(high < 1.0 or low > 1.0),
        reason="",
    )


def _plain(value):
    """A numpy scalar as the Python value it holds (for messages)."""
    return value.item() if isinstance(value, np.generic) else value


def _key_text(key) -> str:
    return ", ".join(f"{name} = {_plain(value)!r}" for name, value in key.items())


def _check_unique(rows: pd.DataFrame, keys: list[str], side: str) -> None:
    duplicated = rows[rows.duplicated(keys, keep=False)]
    if not duplicated.empty:
        first = duplicated.iloc[0][keys]
        raise PairingError(
            f"controller {side} has {len(duplicated)} rows sharing a key, e.g. "
            f"{_key_text(first)}: each condition and replicate must appear once per controller"
        )


def _check_matched(merged: pd.DataFrame, keys: list[str]) -> None:
    for side, other in (("A", "B"), ("B", "A")):
        lonely = merged[merged["_merge"] == ("left_only" if side == "A" else "right_only")]
        if not lonely.empty:
            raise PairingError(
                f"{len(lonely)} rows of controller {side} have no partner of controller "
                f"{other}, e.g. {_key_text(lonely.iloc[0][keys])}: both controllers must be run "
                "on the same conditions and replicates"
            )


def _check_seeds(merged: pd.DataFrame, keys: list[str], seeds: list[str]) -> None:
    for seed in seeds:
        a, b = merged[f"{seed}_a"], merged[f"{seed}_b"]
        # A replicate that never ran (its run stopped first) has no seeds to compare.
        differ = a.notna() & b.notna() & (a != b)
        if differ.any():
            row = merged[differ].iloc[0]
            raise PairingError(
                f"{seed} differs within a pair ({_plain(row[f'{seed}_a'])!r} for A, "
                f"{_plain(row[f'{seed}_b'])!r} for B) at {_key_text(row[keys])}: a pair must share "
                "its seeds"
            )


def pair_replicates(
    rows: pd.DataFrame,
    is_a: pd.Series,
    is_b: pd.Series,
    condition: Sequence[str],
    metrics: Sequence[str],
    replicate: str = REPLICATE,
) -> PairedReplicates:
    """Pair each replicate of controller A with the replicate of controller B that has the
    same condition and replicate index (hence the same seeds).

    Parameters
    ----------
    rows : pandas.DataFrame
        One row per replicate (:func:`prr_experiments.reports.replicates.replicate_rows`): the
        condition columns, ``replicate``, ``status``, the metrics and, if present, ``run_dir``,
        ``reason`` and seed columns (names ending in ``_seed``).
    is_a, is_b : pandas.Series of bool
        Which rows are controller A and which are controller B (disjoint).
    condition : sequence of str
        The columns that define a condition (what a pair has in common besides the replicate).
    metrics : sequence of str
        The metrics to carry into the pairs.
    replicate : str
        The replicate index column.

    Returns
    -------
    PairedReplicates
        The pairs whose two replicates completed, and the pairs excluded because one did not.

    Raises
    ------
    PairingError
        If a column is missing, the masks overlap, a controller has two rows with the same key,
        a row has no partner, or the seed columns of a pair differ.
    """
    keys = [*condition, replicate]
    missing = [c for c in [*keys, "status", *metrics] if c not in rows]
    if missing:
        raise PairingError(f"the rows lack the columns {missing}; they have {list(rows.columns)}")
    if (is_a & is_b).any():
        raise PairingError(f"{int((is_a & is_b).sum())} rows are marked as both controllers")
    seeds = [c for c in rows.columns if c.endswith("_seed") and c not in keys]
    carried = [c for c in ("run_dir", "reason") if c in rows]
    columns = list(dict.fromkeys([*keys, "status", *carried, *seeds, *metrics]))
    side_a, side_b = rows.loc[is_a, columns], rows.loc[is_b, columns]
    _check_unique(side_a, keys, "A")
    _check_unique(side_b, keys, "B")
    merged = side_a.merge(side_b, on=keys, how="outer", suffixes=("_a", "_b"), indicator=True)
    _check_matched(merged, keys)
    _check_seeds(merged, keys, seeds)
    done = (merged["status_a"] == "completed") & (merged["status_b"] == "completed")
    renamed = {"run_dir_a": "run_a", "run_dir_b": "run_b"}
    pair_columns = [*keys, *(renamed[c] for c in renamed if c in merged)]
    pair_columns += [f"{m}_{side}" for m in metrics for side in ("a", "b")]
    pairs = merged.rename(columns=renamed).loc[done, pair_columns].reset_index(drop=True)
    excluded = merged.loc[~done, [*keys, "status_a", "status_b"]].reset_index(drop=True)
    reasons = []
    for _, row in merged.loc[~done].iterrows():
        parts = []
        for side in ("a", "b"):
            if row[f"status_{side}"] != "completed":
                why = row.get(f"reason_{side}", "")
                why = "" if not isinstance(why, str) else why
                parts.append(
                    f"{side.upper()} {row[f'status_{side}']}" + (f": {why}" if why else "")
                )
        reasons.append("; ".join(parts))
    excluded["reason"] = pd.Series(reasons, dtype=object)
    return PairedReplicates(pairs, excluded)


def ratio_summary(
    pairs: pd.DataFrame,
    metric: str,
    condition: Sequence[str],
    confidence: float = CONFIDENCE,
    n_resamples: int = RESAMPLES,
    seed: int = SEED,
) -> pd.DataFrame:
    """:func:`ratio_statistics` of ``metric`` for each condition of ``pairs``.

    Parameters
    ----------
    pairs : pandas.DataFrame
        :attr:`PairedReplicates.pairs` (columns ``<metric>_a`` and ``<metric>_b``).
    metric : str
        The metric compared.
    condition : sequence of str
        The condition columns; each distinct combination is one row, in order of first
        appearance in ``pairs``.
    confidence, n_resamples, seed
        As :func:`ratio_statistics` (the same seed for every condition).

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
        stats = ratio_statistics(
            group[columns[0]].to_numpy(),
            group[columns[1]].to_numpy(),
            confidence,
            n_resamples,
            seed,
        )
        row = dict(zip(condition, key, strict=True))
        row.update({name: getattr(stats, name) for name in SUMMARY_COLUMNS})
        rows.append(row)
    return pd.DataFrame(rows, columns=[*condition, *SUMMARY_COLUMNS])
