"""The sentences and formatted tables of the synchronization-family report: the lead, the
answer (which law beats its partner, where and by how much), the ratio tables with their
intervals, and what each section says it shows.

Every number is computed by :mod:`.family_analysis` and worded by :mod:`.wording`; nothing is
typed in.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from prr_experiments.reports.family_analysis import (
    HEADLINE,
    OVERALL,
    Comparison,
    ComparisonResult,
    Family,
    condition_counts,
    extreme_condition,
    overall_row,
)
from prr_experiments.reports.robustness_load import CONDITION
from prr_experiments.reports.wording import made_from, percent_change, with_interval

Results = dict[Comparison, ComparisonResult]
#: What a metric is called in a sentence (the headings say which statistic: RMS).
WORDS = {
    "position_err_rms_mm": "task-space error",
    "contour_err_rms_mm": "contour error",
    "leg_sync_err_rms_mm": "leg synchronization error |L e|",
}

#: Decimals of every ratio and interval: the partners differ by parts per thousand.
DIGITS = 4

#: What the intervals bound when every replicate is the config's one robot.
FIXED_ROBOT = (
    "The replicates of a condition differ only in their random seeds (sensor seeds {sensor}; "
    "the same under every controller: replicate r of a condition is paired across "
    "controllers); the robot, its friction and a step disturbance are the same in every "
    "replicate, so these intervals bound the effect of measurement noise on one robot per "
    "condition, not the variation from robot to robot. A population of robots "
    "(`population=robots`, SPEC 16) draws a robot per replicate; `experiment=robustness` runs "
    "the family that way."
)
#: What the intervals bound when every replicate is a robot drawn from the population.
POPULATION = (
    "Each replicate of a condition is a robot of its own, drawn from SPEC 16's spreads "
    "(`population=robots`, robot seeds {robots}), with its own measurement noise (sensor "
    "seeds {sensor}); replicate r is the same robot under every controller, so it is paired "
    "across controllers. These intervals bound the variation over robots drawn like these (and "
    "their noise), at these conditions; every controller keeps the nominal model."
)
POOLED = " The pooled row ('{overall}') resamples the pairs of every condition together."
PARTNER_TABLE = (
    "Median paired ratio law / its diagonal partner of `{metric}` with its 95 % bootstrap "
    "interval (* where it excludes 1): below 1, coupling the legs makes `{metric}` smaller."
)
REFERENCE_TABLE = (
    "Median paired ratio controller / A-S of `{metric}` with its 95 % bootstrap interval (* "
    "where it excludes 1): below 1, the controller has the smaller `{metric}`."
)
SHARE = (
    "The coupling's share of each law's feedback force: RMS over the run of the norm over the "
    "legs of the part that couples the legs (the law's feedback minus its diagonal partner's at "
    "the same controller state, recomputed from the logs), over the RMS of the feedback force "
    "(the force without its model or feedforward term). Median over the replicates; 0 for a "
    "diagonal law. A share above 1 means the coupling part and the diagonal part of the force "
    "largely cancel."
)
MEDIANS = "Median over the replicates of `{metric}` ({unit}), per condition and controller."


def lead(family: Family) -> str:
    """The paragraph under the title: what the report is made from and how to read it."""
    made = made_from(
        family.sweep_dir, len(family.runs), family.rows["status"], "controllers",
        family.controllers, len(family.conditions),
    )  # fmt: skip
    return made + (
        " Ratios are paired by condition and replicate seed: below 1 the first controller has "
        "the smaller error. A difference is called only "
        "where the 95 % bootstrap interval of the median ratio excludes 1 (marked *). "
        "`prr-report <sweep dir> --name sync-family` rebuilds this report from disk."
    )


def _seed_range(rows: pd.DataFrame, column: str) -> str:
    """``"0-4"`` (or ``"7"``): the smallest and largest of a seed column."""
    seeds = rows[column].dropna().astype(int)
    low, high = int(seeds.min()), int(seeds.max())
    return f"{low}" if low == high else f"{low}-{high}"


def intervals(family: Family) -> str:
    """What the intervals bound, from the seeds the sweep's replicates recorded: measurement
    noise on one robot per condition, or a population of robots (``robot_seed`` recorded)."""
    rows = family.rows
    sensor = _seed_range(rows, "sensor_seed") if "sensor_seed" in rows else "not recorded"
    if "robot_seed" in rows and rows["robot_seed"].notna().any():
        text = POPULATION.format(robots=_seed_range(rows, "robot_seed"), sensor=sensor)
    else:
        text = FIXED_ROBOT.format(sensor=sensor)
    return text + POOLED.format(overall=OVERALL)


def ratio_text(row: pd.Series | None) -> str:
    """``"2.6 % smaller (0.9740 [0.9520, 0.9850])"``; why not, when the ratio is undefined."""
    if row is None:
        return "not recorded"
    if not np.isfinite(row["median_ratio"]):
        return f"undefined ({row['reason']})"
    interval = (
        with_interval(row["median_ratio"], row["ci_low"], row["ci_high"], DIGITS)
        if np.isfinite(row["ci_low"])
        else f"{row['median_ratio']:.{DIGITS}f}, no interval: {row['reason']}"
    )
    return f"{percent_change(row['median_ratio'], words=True)} ({interval})"


def _where(result: ComparisonResult, metric: str) -> str:
    counts = condition_counts(result, metric)
    text = (
        f"better in {counts['better']}, worse in {counts['worse']} and not distinguishable in "
        f"{counts['same']} of {counts['defined']} conditions"
    )
    for best, word in ((True, "largest gain"), (False, "largest loss")):
        row = extreme_condition(result, metric, best)
        if row is not None:
            text += f"; {word} {row[CONDITION]} ({percent_change(row['median_ratio'])})"
    return text


def _verdict(results: Results) -> str | None:
    """Which law beats its partner by the most on the pooled task-space error, and the range
    of every law's pooled change; None without a defined pooled ratio."""
    pooled = {
        comparison.a: row
        for comparison, result in results.items()
        if comparison.kind == "partner"
        and (row := overall_row(result, HEADLINE)) is not None
        and np.isfinite(row["median_ratio"])
    }
    if not pooled:
        return None
    best = min(pooled, key=lambda law: pooled[law]["median_ratio"])
    changes = [percent_change(row["median_ratio"]) for row in pooled.values()]
    return (
        f"Pooled over the conditions, coupling the legs changes the {WORDS[HEADLINE]} by "
        + ", ".join(f"{change} ({law})" for law, change in zip(pooled, changes, strict=True))
        + f" against each law's diagonal partner; the largest gain is {best}'s, "
        f"{ratio_text(pooled[best])}. Per condition:"
    )


def answer(results: Results) -> list[str]:
    """The answer first: which law gains the most from its coupling, one list item per law
    against its partner (every metric, pooled, and where it differs on the task-space error),
    then every controller against A-S on every metric, pooled. Metrics are RMS over the run."""
    verdict = _verdict(results)
    lines = [verdict] if verdict else []
    for comparison, result in results.items():
        if comparison.kind != "partner" or HEADLINE not in result.summaries:
            continue
        others = "; ".join(
            f"{WORDS[m]} {ratio_text(overall_row(result, m))}" for m in WORDS if m != HEADLINE
        )
        lines.append(
            f"- **{comparison.a} against its partner {comparison.b}**: {WORDS[HEADLINE]} "
            f"{ratio_text(overall_row(result, HEADLINE))} over all conditions, "
            f"{_where(result, HEADLINE)}. {others[:1].upper()}{others[1:]}."
        )
    against = [
        f"- {comparison.a} / A-S: "
        + "; ".join(f"{WORDS[m]} {ratio_text(overall_row(result, m))}" for m in WORDS)
        for comparison, result in results.items()
        if comparison.kind == "A-S" and HEADLINE in result.summaries
    ]
    if against:
        lines += ["Against A-S, pooled over the conditions:", *against]
    return lines or ["No law has its partner in this sweep: nothing to compare."]


def _cell(row: pd.Series) -> str:
    """``ratio [low, high]``, `` *`` when the interval excludes 1; ``-`` when undefined."""
    if not np.isfinite(row["median_ratio"]):
        return "-"
    if not np.isfinite(row["ci_low"]):
        return f"{row['median_ratio']:.{DIGITS}f}"
    text = with_interval(row["median_ratio"], row["ci_low"], row["ci_high"], DIGITS)
    return text + " *" if row["differs"] else text


def ratio_table(results: Results, metric: str, kind: str, order: list[str]) -> pd.DataFrame:
    """One row per condition of ``order`` and the pooled row; one column per comparison of
    ``kind`` with its ratio [95 % interval] (``*``: the interval excludes 1)."""
    table = pd.DataFrame({"condition": [*order, OVERALL]})
    for comparison, result in results.items():
        if comparison.kind != kind or metric not in result.summaries:
            continue
        summary = result.summaries[metric].set_index(CONDITION)
        table[comparison.label] = [
            _cell(summary.loc[c]) if c in summary.index else "-" for c in table["condition"]
        ]
    return table


def failures(failed_runs: int, excluded_pairs: int) -> str:
    """The paragraph of the failures section."""
    return (
        f"{failed_runs} runs did not complete every replicate; {excluded_pairs} pairs were "
        "excluded because one side failed (they count in no ratio)."
    )
