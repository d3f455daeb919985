"""The numbers of the synchronization-family report (SPEC 15, issue 24): which sweep is a
family sweep, each law's paired ratios to its diagonal partner and to A-S per condition and
over all conditions, the coupling's share per law, and the tables of medians and failures.

A family sweep (``experiment=sync_family``) runs every law of the family and its partner on
conditions labelled by ``study.condition``; replicate ``r`` of a condition has the same seeds
under every controller, so replicates are paired by condition and replicate index
(:func:`.pairing.pair_replicates`) and summarised by the one paired bootstrap
(:func:`.statistics.ratio_summary`). Pure pandas: no files, no figures, no sentences.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from prr_experiments.reports.columns import CONTROLLER_COLUMN
from prr_experiments.reports.pairing import pair_replicates
from prr_experiments.reports.replicates import replicate_rows
from prr_experiments.reports.robustness_load import ARM, CONDITION, StudyError
from prr_experiments.reports.statistics import ratio_summary

#: Each law of the family and its diagonal partner (``<law>_diagonal``; SPEC 15).
PARTNERS = {
    "as": "as_diagonal",
    "cross_coupled": "cross_coupled_diagonal",
    "contouring": "contouring_diagonal",
}
#: The reference every law is also compared with: the paper's law.
REFERENCE = "as"
#: The metrics compared: (metrics.json key, what it measures, unit).
METRICS = (
    ("position_err_rms_mm", "task-space position error, RMS", "mm"),
    ("contour_err_rms_mm", "contour error on the true pose, RMS", "mm"),
    ("leg_sync_err_rms_mm", "leg synchronization error |L e|, RMS", "mm"),
)
HEADLINE = METRICS[0][0]
#: Reported per controller beside :data:`METRICS` (medians, not compared in pairs): the largest
#: contour error, and the paper's synchronization error ``eps`` (eq. 8) beside ``|L e|``.
MEDIAN_ONLY = (
    ("contour_err_max_mm", "contour error on the true pose, largest", "mm"),
    ("sync_err_rms_mm_s", "the paper's synchronization error eps (eq. 8) as logged, RMS", "mm/s"),
)
#: The coupling's share of the feedback force (a property of a law, not compared in pairs).
SHARE = "coupling_share"
#: The label of the row that pools every condition's pairs.
OVERALL = "all conditions"


class FamilyError(StudyError):
    """A sweep that is not a family sweep (no condition labels, or no law with its partner);
    a :class:`.robustness_load.StudyError`, as ``prr-report`` reports those."""


@dataclass(frozen=True)
class Comparison:
    """Controller ``a`` against controller ``b``, ``kind`` ``"partner"`` or ``"A-S"``."""

    a: str
    b: str
    kind: str

    @property
    def label(self) -> str:
        return f"{self.a} / {self.b}"


@dataclass(frozen=True)
class ComparisonResult:
    """One comparison: per metric, :func:`.statistics.ratio_summary` by condition with an
    :data:`OVERALL` row last; the completed pairs; the pairs excluded with their reason."""

    summaries: dict[str, pd.DataFrame]
    pairs: pd.DataFrame
    excluded: pd.DataFrame


@dataclass(frozen=True)
class Family:
    """A family sweep as the report reads it: its directory, one row per job
    (:attr:`.load.SweepRuns.runs`) and one row per replicate (:func:`.replicates.replicate_rows`)."""

    sweep_dir: Path
    runs: pd.DataFrame
    rows: pd.DataFrame

    @property
    def controllers(self) -> list[str]:
        """The controllers, in job order."""
        return list(dict.fromkeys(self.runs[CONTROLLER_COLUMN].dropna()))

    @property
    def conditions(self) -> list[str]:
        """The conditions, in job order."""
        return list(dict.fromkeys(self.runs[CONDITION].dropna()))


def is_family(runs: pd.DataFrame) -> bool:
    """Whether a sweep's runs are a family sweep: labelled by condition but not by a study arm,
    with at least one law of :data:`PARTNERS` and its partner among the controllers."""
    if CONDITION not in runs or CONTROLLER_COLUMN not in runs or not runs[CONDITION].notna().any():
        return False
    if ARM in runs and runs[ARM].notna().any():
        return False
    controllers = set(runs[CONTROLLER_COLUMN].dropna())
    return any(law in controllers and partner in controllers for law, partner in PARTNERS.items())


def family_of(sweep_dir: Path, runs: pd.DataFrame) -> Family:
    """The :class:`Family` of runs already read from ``sweep_dir``.

    Raises
    ------
    FamilyError
        If the runs are not a family sweep (:func:`is_family`).
    """
    if not is_family(runs):
        raise FamilyError(
            f"{sweep_dir} is not a synchronization-family sweep: its runs need study.condition "
            f"labels, no study.arm, and a law with its partner among {sorted(PARTNERS.items())}"
        )
    return Family(Path(sweep_dir), runs, replicate_rows(runs))


def comparisons(controllers: list[str]) -> list[Comparison]:
    """Each law against its partner, then every other controller against A-S, of those in
    ``controllers``."""
    found = [
        Comparison(law, partner, "partner")
        for law, partner in PARTNERS.items()
        if law in controllers and partner in controllers
    ]
    if REFERENCE in controllers:
        found += [Comparison(c, REFERENCE, "A-S") for c in controllers if c != REFERENCE]
    return found


def compare(rows: pd.DataFrame, comparison: Comparison) -> ComparisonResult:
    """The per-condition and overall ratio summaries of ``comparison`` for each metric of
    :data:`METRICS` that the replicate ``rows`` recorded."""
    names = [m for m, _, _ in METRICS if m in rows]
    controller = rows[CONTROLLER_COLUMN]
    paired = pair_replicates(
        rows, controller == comparison.a, controller == comparison.b, [CONDITION], names
    )
    pooled = paired.pairs.assign(**{CONDITION: OVERALL})
    summaries = {
        m: pd.concat(
            [ratio_summary(paired.pairs, m, [CONDITION]), ratio_summary(pooled, m, [CONDITION])],
            ignore_index=True,
        )
        for m in names
    }
    return ComparisonResult(summaries, paired.pairs, paired.excluded)


def compare_family(family: Family) -> dict[Comparison, ComparisonResult]:
    """:func:`compare` for every comparison among the family's controllers."""
    return {c: compare(family.rows, c) for c in comparisons(family.controllers)}


def by_condition(family: Family, metric: str, pooled: bool = False) -> pd.DataFrame:
    """The median of ``metric`` over each condition's completed replicates, per controller:
    one row per condition (and, with ``pooled``, :data:`OVERALL`, the median over every
    condition's: only for a scale-free metric), one column per controller; empty when the
    sweep did not record ``metric``."""
    rows = family.rows
    if metric not in rows:
        return pd.DataFrame()
    done = rows[rows["status"] == "completed"]
    table = done.pivot_table(
        index=CONDITION, columns=CONTROLLER_COLUMN, values=metric, aggfunc="median"
    )
    table = table.reindex(index=family.conditions, columns=family.controllers)
    if pooled:
        table.loc[OVERALL] = done.groupby(CONTROLLER_COLUMN)[metric].median()
    return table.rename_axis(index="condition", columns=None).reset_index()


def ratios_table(results: dict[Comparison, ComparisonResult]) -> pd.DataFrame:
    """Every summary row of every comparison and metric, labelled (``ratios.csv``)."""
    tables = [
        summary.assign(comparison=comparison.label, kind=comparison.kind, metric=metric)
        for comparison, result in results.items()
        for metric, summary in result.summaries.items()
    ]
    return pd.concat(tables, ignore_index=True) if tables else pd.DataFrame()


def overall_row(result: ComparisonResult, metric: str) -> pd.Series | None:
    """The :data:`OVERALL` summary row of ``metric``; None when it was not recorded."""
    summary = result.summaries.get(metric)
    if summary is None:
        return None
    return summary[summary[CONDITION] == OVERALL].iloc[0]


def condition_counts(result: ComparisonResult, metric: str) -> dict[str, int]:
    """In how many conditions (not the pooled row) A is ``better``, ``worse`` or ``same``
    (the interval of the median ratio is below 1, above 1, or includes it), of ``defined``."""
    summary = result.summaries[metric]
    defined = summary[(summary[CONDITION] != OVERALL) & np.isfinite(summary["median_ratio"])]
    better = int((defined["differs"] & (defined["ci_high"] < 1.0)).sum())
    worse = int((defined["differs"] & (defined["ci_low"] > 1.0)).sum())
    return {
        "defined": len(defined),
        "better": better,
        "worse": worse,
        "same": len(defined) - better - worse,
    }


def extreme_condition(result: ComparisonResult, metric: str, best: bool) -> pd.Series | None:
    """The condition where A is most clearly better (``best``) or worse: the smallest (largest)
    median ratio among those whose interval is below (above) 1; None if there is none."""
    summary = result.summaries[metric]
    rows = summary[(summary[CONDITION] != OVERALL) & summary["differs"]]
    rows = rows[rows["ci_high"] < 1.0] if best else rows[rows["ci_low"] > 1.0]
    if rows.empty:
        return None
    return rows.loc[rows["median_ratio"].idxmin() if best else rows["median_ratio"].idxmax()]


def failed_runs(runs: pd.DataFrame) -> pd.DataFrame:
    """The runs that did not complete (every replicate): job, condition, controller, status,
    reason."""
    failed = runs[runs["status"] != "completed"]
    columns = [c for c in ("job", CONDITION, CONTROLLER_COLUMN, "status", "reason") if c in failed]
    return failed[columns].rename(columns={CONDITION: "condition", CONTROLLER_COLUMN: "controller"})
