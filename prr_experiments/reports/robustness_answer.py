"""The answer a robustness report opens with (issue 25): at most :data:`MAX_WORDS` words, made
from the numbers, saying which synchronization beats its diagonal partner, where and by how
much, and which tuned arm is best overall, each with its 95 % interval.

Every number is a cell of the report's overall tables (:func:`overall_cells`), written the same
way (:func:`.wording.with_interval`): the paragraph and the tables cannot disagree.
"""

from __future__ import annotations

import pandas as pd

from prr_experiments.reports.robustness_analysis import (
    ComparisonResult,
    overall_table,
    ranking,
    tally,
)
from prr_experiments.reports.robustness_load import CONDITION, COUPLING, HEADLINE, Comparison
from prr_experiments.reports.wording import with_interval

#: The paragraph's length limit, in words (whitespace-separated tokens).
MAX_WORDS = 150
#: The overall tables' columns of a typical ratio and of a probability of improvement.
RATIO_CELL = "typical ratio exp(IQM) [95 %]"
CHANCE_CELL = "P(first better) [95 %]"

Results = dict[Comparison, ComparisonResult]


def overall_cells(table: pd.DataFrame) -> pd.DataFrame:
    """An :func:`.robustness_analysis.overall_table` (or ranking) as the report prints it: the
    typical ratio and the probability of improvement as ``value [low, high]`` cells."""
    shown = table.drop(columns=["low", "high", "p_improvement", "p_low", "p_high"])
    shown[RATIO_CELL] = [
        with_interval(*values) for values in table[["typical_ratio", "low", "high"]].to_numpy()
    ]
    shown[CHANCE_CELL] = [
        with_interval(*values, digits=2)
        for values in table[["p_improvement", "p_low", "p_high"]].to_numpy()
    ]
    return shown.drop(columns=["typical_ratio"])


def _where(result: ComparisonResult, places: int) -> str:
    counts = tally(result.summaries[HEADLINE])
    text = f"better in {counts.better} of {counts.conditions} conditions"
    best = counts.best.head(places)
    if places and len(best):
        listed = ", ".join(
            f"{row[CONDITION]} ({row['median_ratio']:.3f})" for _, row in best.iterrows()
        )
        text += f", most in {listed}"
    return text


def _coupling_sentences(results: Results, cells: pd.DataFrame, places: int) -> list[str]:
    """Which synchronizing laws beat, lose to or tie with their diagonal partners."""
    coupled = cells[cells["question"] == COUPLING].set_index("comparison")
    if coupled.empty:
        return ["No synchronizing law has its diagonal partner in this study."]
    by_label = {c.label: r for c, r in results.items()}
    numbers = overall_table({c: r for c, r in results.items() if c.label in coupled.index})
    verdict = numbers.set_index("comparison")
    groups = {
        "Beats its diagonal partner": verdict.index[verdict["high"] < 1.0],
        "Worse than its partner": verdict.index[verdict["low"] > 1.0],
    }
    groups["Not distinguishable"] = verdict.index.difference(
        groups["Beats its diagonal partner"].union(groups["Worse than its partner"]), sort=False
    )
    sentences = []
    for heading, labels in groups.items():
        if not len(labels):
            continue
        parts = [f"{label} {coupled.loc[label, RATIO_CELL]}" for label in labels]
        if heading == "Beats its diagonal partner":
            parts = [
                f"{p}, {_where(by_label[label], places)}"
                for p, label in zip(parts, labels, strict=True)
            ]
        sentences.append(f"{heading}: {'; '.join(parts)}.")
    if not len(groups["Beats its diagonal partner"]):
        sentences.insert(0, "No synchronization beats its diagonal partner overall.")
    return sentences


def _best_sentence(results: Results) -> str:
    numbers = ranking(results)
    if numbers.empty:
        return "No tuned arm has tuned PD beside it: no overall ranking."
    ranked = overall_cells(numbers)
    first = ranked.iloc[0]
    lowest = f"{first['arm']}, {first[RATIO_CELL]} (P(better) {first[CHANCE_CELL]})"
    if numbers["high"].iloc[0] < 1.0:
        sentence = f"Best tuned arm overall, against tuned PD: {lowest}"
    else:
        sentence = f"No tuned arm beats tuned PD overall; the lowest ratio is {lowest}"
    if len(ranked) > 1:
        overlap = numbers["high"].iloc[0] >= numbers["low"].iloc[1]
        sentence += f"; next {ranked.iloc[1]['arm']} {ranked.iloc[1][RATIO_CELL]}"
        sentence += ", the intervals overlap" if overlap else ", the intervals apart"
    return sentence + "."


def answer(results: Results) -> str:
    """The opening paragraph: the coupling verdicts and the best tuned arm, at most
    :data:`MAX_WORDS` words (fewer conditions named where the comparisons are many).

    Parameters
    ----------
    results : dict of Comparison to ComparisonResult
        :func:`.robustness_analysis.compare_all` of the held-out study.

    Returns
    -------
    str
        One paragraph; its ratios and probabilities are cells of :func:`overall_cells`.
    """
    cells = overall_cells(overall_table(results))
    intro = (
        f"`{HEADLINE}`, typical paired ratio exp(IQM) over all robots of all conditions "
        "[95 % two-level bootstrap interval]; below 1 the first arm is better."
    )
    paragraph = ""
    for places in (2, 1, 0):
        sentences = [intro, *_coupling_sentences(results, cells, places), _best_sentence(results)]
        paragraph = " ".join(sentences)
        if len(paragraph.split()) <= MAX_WORDS:
            break
    return paragraph
