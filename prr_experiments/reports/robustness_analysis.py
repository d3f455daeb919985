"""The numbers of a robustness report: per comparison and condition, the paired-ratio statistics
of every metric (:mod:`.statistics`), their tally over the conditions, each comparison's overall
answer over all conditions and robots (:mod:`.population`), the share of A-S's benefit that
survives gain matching, and the tables of conditions, failures and job directories.

Replicates (robots) are paired by condition and replicate (:func:`.pairing.pair_replicates`); a
difference is called only where the interval excludes 1. Pure pandas: no files, no figures, no
sentences.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from prr_experiments.reports.pairing import REPLICATE, pair_replicates, paired_ratio
from prr_experiments.reports.population import OverallStatistics, overall_statistics
from prr_experiments.reports.robustness_load import (
    ARM,
    CONDITION,
    DESCRIPTION,
    HEADLINE,
    METRICS,
    SPLIT,
    SYNC_METRIC,
    Comparison,
    Study,
    baseline_comparisons,
    comparisons,
)
from prr_experiments.reports.statistics import (
    bootstrap_interval,
    ratio_summary,
    surviving_fraction,
)


@dataclass(frozen=True)
class ComparisonResult:
    """One comparison of a study.

    Parameters
    ----------
    summaries : dict of str to pandas.DataFrame
        Per metric, :func:`.statistics.ratio_summary` by condition.
    pairs : pandas.DataFrame
        The completed pairs (:attr:`.pairing.PairedReplicates.pairs`).
    excluded : pandas.DataFrame
        The pairs left out because one side did not complete, with the reason.
    overall : dict of str to OverallStatistics
        Per metric of :data:`OVERALL_METRICS` recorded, the answer over all conditions and
        robots (:func:`.population.overall_statistics`).
    """

    summaries: dict[str, pd.DataFrame]
    pairs: pd.DataFrame
    excluded: pd.DataFrame
    overall: dict[str, OverallStatistics]


#: The metrics of each comparison's overall answer: the headline and the synchronization error.
OVERALL_METRICS = (HEADLINE, SYNC_METRIC)


def log_ratios(pairs: pd.DataFrame, metric: str) -> list[np.ndarray]:
    """Per condition of ``pairs`` (in order of first appearance), ``log(|a| / |b|)`` of its
    pairs (NaN where the ratio is undefined)."""
    with np.errstate(divide="ignore"):
        return [
            np.log(paired_ratio(group[f"{metric}_a"], group[f"{metric}_b"]))
            for _, group in pairs.groupby(CONDITION, sort=False)
        ]


def compare(rows: pd.DataFrame, comparison: Comparison, metrics=METRICS) -> ComparisonResult:
    """Per-condition ratio summaries of ``comparison`` for each metric of ``metrics`` that the
    replicate ``rows`` have, and its overall answer for those of :data:`OVERALL_METRICS`."""
    names = [m for m, _, _ in metrics if m in rows]
    paired = pair_replicates(
        rows, rows[ARM] == comparison.a, rows[ARM] == comparison.b, [CONDITION], names
    )
    summaries = {m: ratio_summary(paired.pairs, m, [CONDITION]) for m in names}
    overall = {
        m: overall_statistics(log_ratios(paired.pairs, m)) for m in OVERALL_METRICS if m in names
    }
    return ComparisonResult(summaries, paired.pairs, paired.excluded, overall)


def compare_all(study: Study) -> dict[Comparison, ComparisonResult]:
    """:func:`compare` for every comparison among the study's arms (:func:`.comparisons`)."""
    return {c: compare(study.rows, c) for c in comparisons(study.arms)}


@dataclass(frozen=True)
class Tally:
    """How one comparison fares over the conditions (those with a defined ratio).

    Parameters
    ----------
    conditions, better, worse, same : int
        Conditions, and where A-S is better, worse or not distinguishable (the interval of the
        median ratio is below 1, above 1, or includes it).
    median, low, high : float
        The median and range of the per-condition median ratios; NaN without a condition.
    best, worst : pandas.DataFrame
        The two conditions where A-S is most clearly better, and worse (summary rows).
    """

    conditions: int
    better: int
    worse: int
    same: int
    median: float
    low: float
    high: float
    best: pd.DataFrame
    worst: pd.DataFrame


def tally(summary: pd.DataFrame) -> Tally:
    """The :class:`Tally` of one comparison's :func:`.statistics.ratio_summary`."""
    defined = summary[np.isfinite(summary["median_ratio"])]
    better = defined["differs"] & (defined["ci_high"] < 1.0)
    worse = defined["differs"] & (defined["ci_low"] > 1.0)
    ratios = defined["median_ratio"]
    return Tally(
        conditions=len(defined),
        better=int(better.sum()),
        worse=int(worse.sum()),
        same=int(len(defined) - better.sum() - worse.sum()),
        median=float(ratios.median()) if len(defined) else np.nan,
        low=float(ratios.min()) if len(defined) else np.nan,
        high=float(ratios.max()) if len(defined) else np.nan,
        best=defined[better].nsmallest(2, "median_ratio"),
        worst=defined[worse].nlargest(2, "median_ratio"),
    )


def pooled(results: dict[Comparison, ComparisonResult]) -> pd.DataFrame:
    """Per comparison: the :func:`tally` of the headline metric over the conditions."""
    rows = []
    for comparison, result in results.items():
        counts = tally(result.summaries[HEADLINE])
        rows.append(
            {
                "comparison": comparison.label,
                "partner": comparison.partner,
                "conditions": counts.conditions,
                "first better": counts.better,
                "first worse": counts.worse,
                "no difference": counts.same,
                "median ratio": counts.median,
                "lowest": counts.low,
                "highest": counts.high,
            }
        )
    return pd.DataFrame(rows)


def overall_table(
    results: dict[Comparison, ComparisonResult], metric: str = HEADLINE
) -> pd.DataFrame:
    """Per comparison with ``metric``: its question, the conditions and pairs, the typical
    ratio ``exp(IQM)`` and ``P(first better)`` with their 95 % two-level intervals, and whether
    the ratio's interval excludes 1 (``overall.csv``)."""
    rows = [
        {
            "question": comparison.question,
            "comparison": comparison.label,
            "metric": metric,
            **{name: getattr(stats, name) for name in OVERALL_FIELDS},
            "differs": stats.differs,
        }
        for comparison, result in results.items()
        if (stats := result.overall.get(metric)) is not None
    ]
    return pd.DataFrame(
        rows, columns=["question", "comparison", "metric", *OVERALL_FIELDS, "differs"]
    )


#: The fields of :class:`.population.OverallStatistics` in :func:`overall_table`.
OVERALL_FIELDS = (
    "conditions",
    "pairs",
    "typical_ratio",
    "low",
    "high",
    "p_improvement",
    "p_low",
    "p_high",
)


def ranking(results: dict[Comparison, ComparisonResult], metric: str = HEADLINE) -> pd.DataFrame:
    """ "Which tuned arm is best overall": :func:`overall_table` of every tuned arm against tuned
    PD (:func:`.robustness_load.baseline_comparisons`), lowest typical ratio first, with the
    arm's name (``arm``) and its rank."""
    chosen = {c: results[c] for c in baseline_comparisons(list(results))}
    table = overall_table(chosen, metric)
    table.insert(0, "arm", [label.split(" / ")[0] for label in table["comparison"]])
    table = table.sort_values("typical_ratio", kind="stable", ignore_index=True)
    table.insert(0, "rank", range(1, len(table) + 1))
    return table


def ratios_table(results: dict[Comparison, ComparisonResult]) -> pd.DataFrame:
    """Every summary row of every comparison and metric, labelled (``ratios.csv``)."""
    tables = [
        summary.assign(comparison=comparison.label, metric=metric)
        for comparison, result in results.items()
        for metric, summary in result.summaries.items()
    ]
    return pd.concat(tables, ignore_index=True)


def _surviving_row(adaptive: ComparisonResult, matched: ComparisonResult, condition, metric):
    """``pairs``, ``surviving``, ``low``, ``high`` of one A-S arm in one condition."""
    a = adaptive.pairs[adaptive.pairs[CONDITION] == condition]
    m = matched.pairs[matched.pairs[CONDITION] == condition]
    # Each replicate's two ratios share its A-S run: they are resampled together.
    both = a.merge(m, on=[CONDITION, REPLICATE], suffixes=("_ad", "_m"))
    row = {"pairs": len(both), "surviving": np.nan, "low": np.nan, "high": np.nan}
    summary = adaptive.summaries[metric].set_index(CONDITION)
    if len(both) < 2 or condition not in summary.index:
        return row
    stats = summary.loc[condition]
    if not (stats["differs"] and stats["ci_high"] < 1.0):
        return row  # no benefit over plain adaptive to attribute
    ratios = tuple(
        paired_ratio(both[f"{metric}_a_{side}"], both[f"{metric}_b_{side}"]) for side in ("ad", "m")
    )
    row["surviving"] = float(surviving_fraction(*ratios))
    row["low"], row["high"] = bootstrap_interval(surviving_fraction, ratios)
    return row


def surviving_table(
    results: dict[Comparison, ComparisonResult], order: list[str], metric: str = HEADLINE
) -> pd.DataFrame:
    """Per condition and A-S arm with both adaptive partners: how much of its benefit over
    plain adaptive survives gain matching, :func:`.statistics.surviving_fraction` with its
    :func:`.statistics.bootstrap_interval` (columns ``arm``, ``condition``, ``pairs``,
    ``surviving``, ``low``, ``high``). Undefined where the interval of the ratio to plain
    adaptive is not below 1: no benefit to attribute."""
    by_arm: dict[str, dict[str, ComparisonResult]] = {}
    for comparison, result in results.items():
        by_arm.setdefault(comparison.a, {})[comparison.partner] = result
    rows = []
    for arm, partners in by_arm.items():
        if "plain adaptive" not in partners or "matched adaptive" not in partners:
            continue
        for condition in order:
            row = _surviving_row(
                partners["plain adaptive"], partners["matched adaptive"], condition, metric
            )
            rows.append({"arm": arm, "condition": condition} | row)
    return pd.DataFrame(rows)


def conditions_table(study: Study) -> pd.DataFrame:
    """The conditions with their split and description, the peak torque under A-S, the number
    of runs and of failed runs."""
    runs = study.runs
    rows = []
    for condition in study.conditions:
        of = runs[runs[CONDITION] == condition]
        reference = of[of[ARM].astype(str).str.startswith("as_")]
        peak = reference["torque_max_Nm"].max() if "torque_max_Nm" in reference else np.nan
        rows.append(
            {
                "condition": condition,
                "split": of[SPLIT].iloc[0] if SPLIT in of else "",
                "what": of[DESCRIPTION].iloc[0] if DESCRIPTION in of else "",
                "peak torque (N*m), A-S": peak,
                "runs": len(of),
                "failed runs": int((of["status"] != "completed").sum()),
            }
        )
    return pd.DataFrame(rows)


def failed_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that did not complete: job, condition, arm, status, reason."""
    failed = runs[runs["status"] != "completed"]
    columns = [c for c in ("job", CONDITION, ARM, "status", "reason") if c in failed]
    return failed[columns].rename(columns={CONDITION: "condition", ARM: "arm"})


def run_index(runs: pd.DataFrame) -> pd.DataFrame:
    """Where every number comes from: the job directory of each (condition, arm)."""
    table = runs[[CONDITION, ARM, "job"]].rename(columns={CONDITION: "condition", ARM: "arm"})
    return table.pivot_table(index="condition", columns="arm", values="job", aggfunc="first")
