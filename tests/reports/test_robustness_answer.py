"""The robustness report's opening paragraph (issue 25): at most 150 words, and every number in
it is a cell of the overall tables printed under it."""

import re

import numpy as np
import pandas as pd
import pytest

from prr_experiments.reports.pairing import REPLICATE
from prr_experiments.reports.robustness_analysis import compare, overall_table, ranking
from prr_experiments.reports.robustness_answer import (
    CHANCE_CELL,
    MAX_WORDS,
    RATIO_CELL,
    answer,
    overall_cells,
)
from prr_experiments.reports.robustness_load import ARM, CONDITION, HEADLINE, comparisons

LAWS = ["as", "adaptive", "matched", "pd", "cross_coupled", "cross_coupled_diagonal"]
LAWS += ["contouring", "contouring_diagonal"]
#: A ratio or probability with its interval, as the report writes it.
CELL = r"\d+\.\d+ \[\d+\.\d+, \d+\.\d+\]"


def _population_study(coupling_gain: float, seed: int = 0) -> dict:
    """16 arms on 24 long-named conditions x 12 robots; each arm's error is PD's times its own
    factor (with noise), a coupled law's its diagonal partner's times ``coupling_gain``."""
    rng = np.random.default_rng(seed)
    arms = ["as_paper", "adaptive_paper", "matched_paper", *(f"{x}_default" for x in LAWS[3:])]
    arms += [f"{law}_tuned" for law in LAWS]
    conditions = [f"multisine_periodic_leg{i}_unequal" for i in range(24)]
    base = rng.lognormal(0.0, 0.3, (len(conditions), 12))
    rows = []
    for arm in arms:
        law = arm.rsplit("_", 1)[0]
        partner = {"as": "matched"}.get(law, f"{law}_diagonal")
        factors = {"matched": 0.6, "cross_coupled_diagonal": 0.7, "contouring_diagonal": 0.8}
        factor = factors.get(law, 1.0 if law == "pd" else 0.95)
        if partner in factors:
            factor = factors[partner] * coupling_gain
        error = base * factor * rng.lognormal(0.0, 0.02, base.shape)
        for c, condition in enumerate(conditions):
            for r in range(12):
                rows.append((arm, condition, r, "completed", error[c, r], error[c, r] * 2))
    columns = [ARM, CONDITION, REPLICATE, "status", HEADLINE, "sync_err_rms_mm_s"]
    frame = pd.DataFrame(rows, columns=columns)
    return {c: compare(frame, c) for c in comparisons(arms)}


@pytest.fixture(scope="module")
def everything_better():
    # Every synchronizing law clearly beats its partner: the longest paragraph.
    return _population_study(coupling_gain=0.9)


def test_the_paragraph_is_at_most_150_words_when_everything_differs(everything_better):
    paragraph = answer(everything_better)
    assert len(paragraph.split()) <= MAX_WORDS
    assert paragraph.count("/ ") >= 6  # all six coupling comparisons are named
    assert "Best tuned arm overall, against tuned PD: as_tuned" in paragraph


def test_the_paragraphs_numbers_are_the_tables(everything_better):
    paragraph = answer(everything_better)
    cells = overall_cells(overall_table(everything_better)).set_index("comparison")
    named = re.findall(rf"(\w+ / \w+) ({CELL})", paragraph)
    assert len(named) >= 6
    for label, cell in named:
        assert cells.loc[label, RATIO_CELL] == cell
        value, low, high = map(float, re.findall(r"\d+\.\d+", cell))
        numbers = overall_table(everything_better).set_index("comparison").loc[label]
        assert np.allclose(
            [value, low, high], numbers[["typical_ratio", "low", "high"]].astype(float), atol=5e-4
        )
    best = overall_cells(ranking(everything_better)).iloc[0]
    stated = re.search(rf"against tuned PD: (\w+), ({CELL}) \(P\(better\) ({CELL})\)", paragraph)
    assert stated.groups() == (best["arm"], best[RATIO_CELL], best[CHANCE_CELL])
    # Where: the conditions named after each comparison are its per-condition table's, with
    # its medians.
    by_label = {c.label: r for c, r in everything_better.items()}
    for part in paragraph.split("; "):
        found = re.match(rf".*?(\w+ / \w+) {CELL}, better in (\d+) of (\d+) conditions", part)
        if found is None:
            continue
        summary = by_label[found.group(1)].summaries[HEADLINE].set_index(CONDITION)
        assert int(found.group(3)) == len(summary)
        for condition, median in re.findall(r"(multisine\w+) \((\d\.\d{3})\)", part):
            assert f"{summary.loc[condition, 'median_ratio']:.3f}" == median


def test_no_difference_says_so():
    results = _population_study(coupling_gain=1.0)
    paragraph = answer(results)
    assert paragraph.count("No synchronization beats its diagonal partner overall.") == 1
    assert len(paragraph.split()) <= MAX_WORDS
