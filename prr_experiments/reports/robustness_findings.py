"""The sentences and formatted tables of a robustness report: the lead, the main finding, the
per-condition tables of ratios with their intervals, and what each section says it shows.

Every number is computed by :mod:`.robustness_analysis` and worded by :mod:`.wording`; nothing
is typed in.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from prr_experiments.reports.robustness_analysis import ComparisonResult, tally
from prr_experiments.reports.robustness_load import CONDITION, HEADLINE, Comparison, Study
from prr_experiments.reports.wording import made_from, percent_change, with_interval

#: What the overall tables show.
OVERALL = (
    "Each comparison's answer over all robots of all held-out conditions: the typical paired "
    "ratio exp(IQM of log ratio) and the probability that the first arm is better in a pair "
    "(ties half), each with its 95 % stratified two-level bootstrap interval (conditions "
    "resampled, then robots within each: it bounds which robots and which conditions were "
    "drawn). Per-condition numbers are in the tables below and in `ratios.csv`; these in "
    "`overall.csv`."
)
RANKING = (
    "Which tuned arm is best overall: every tuned arm against tuned PD, the common baseline, "
    "lowest typical ratio first. Arms whose intervals overlap are not distinguishable."
)
FOREST = (
    "The overall answers first, then per condition the laws against their diagonal partners: "
    "the median paired ratio over robots with its 95 % bootstrap interval."
)
#: What the per-condition tables show.
PER_CONDITION = (
    "Median paired ratio first / second arm of `{metric}` with its 95 % bootstrap interval over "
    "robots (* where it excludes 1), and the probability that the first is better in a pair."
)
SURVIVING = (
    "The share of A-S's benefit over plain adaptive that survives against plain adaptive with "
    "A-S's own e_dot and e gains (matched adaptive): 1 means all of it is the synchronization "
    "(the coupling term and A-S's own u in Y theta_hat), 0 all of it the larger velocity gain, "
    "below 0 the matched controller beats A-S. 95 % paired bootstrap interval; '-' where A-S "
    "has no benefit over plain adaptive to attribute."
)
LEGS = (
    "Each leg's tracking error under A-S and its partners (replicate 0): does coupling spread a "
    "one-leg error to the healthy legs, or remove the synchronization error?"
)
TRAINING = (
    "The same comparison on the training conditions (`{train_dir}`) beside the held-out ones: "
    "does what holds where the gains were tuned hold elsewhere?"
)


def lead(study: Study) -> str:
    """The paragraph under the title: what the report is made from and how to read it."""
    made = made_from(
        study.sweep_dir, len(study.runs), study.rows["status"], "arms", study.arms,
        len(study.conditions),
    )  # fmt: skip
    return made + (
        " Ratios are the first arm over the second, paired by condition and "
        "replicate (one robot per replicate, the same for every arm): below 1 the first is "
        "better. A difference is called only where the 95 % bootstrap interval excludes 1 "
        "(marked *)."
    )


def _extreme(frame: pd.DataFrame) -> str:
    return ", ".join(
        f"{row[CONDITION]} ({percent_change(row['median_ratio'])}, 95 % interval "
        f"{percent_change(row['ci_low'])} to {percent_change(row['ci_high'])})"
        for _, row in frame.iterrows()
    )


def main_finding(results: dict[Comparison, ComparisonResult], metric_label: str) -> list[str]:
    """One list item per comparison with a defined ratio: its :func:`.tally` over the
    held-out conditions, intervals included."""
    lines = []
    for comparison, result in results.items():
        counts = tally(result.summaries[HEADLINE])
        if not counts.conditions:
            continue
        lines.append(
            f"- **{comparison.a} vs {comparison.partner} ({comparison.b})**, {metric_label}: "
            f"{comparison.a} is better in {counts.better}, worse in {counts.worse} and not "
            f"distinguishable in {counts.same} of {counts.conditions} held-out conditions "
            f"(95 % bootstrap interval of the median paired ratio excluding 1 or not). The "
            f"median over conditions of the per-condition median change is "
            f"{percent_change(counts.median)} (from {percent_change(counts.low)} to "
            f"{percent_change(counts.high)}). Largest gains: {_extreme(counts.best) or 'none'}; "
            f"largest losses: {_extreme(counts.worst) or 'none'}."
        )
    return lines


def _ratio_cell(row: pd.Series) -> str:
    """``ratio [low, high]``, `` *`` when the interval excludes 1; ``-`` when undefined."""
    if not np.isfinite(row["median_ratio"]):
        return "-"
    text = with_interval(row["median_ratio"], row["ci_low"], row["ci_high"])
    return text + " *" if row["differs"] else text


def condition_table(
    results: dict[Comparison, ComparisonResult], metric: str, order: list[str]
) -> pd.DataFrame:
    """One row per condition of ``order``; per comparison its ratio [95 % interval] (``*``: the
    interval excludes 1) and the probability that the first arm is better in a pair."""
    table = pd.DataFrame({"condition": order})
    for comparison, result in results.items():
        summary = result.summaries[metric].set_index(CONDITION)
        cells, chances = [], []
        for condition in order:
            if condition in summary.index:
                row = summary.loc[condition]
                cells.append(_ratio_cell(row))
                chances.append(row["p_improvement"])
            else:
                cells.append("-")
                chances.append(np.nan)
        table[comparison.label] = cells
        table[f"P(first better), {comparison.label}"] = chances
    return table


def failures(failed_runs: int, excluded_pairs: int) -> str:
    """The paragraph of the failures section."""
    return (
        f"{failed_runs} runs did not complete; {excluded_pairs} pairs were excluded because one "
        "side failed or is missing from the sweep (they count in no ratio)."
    )
