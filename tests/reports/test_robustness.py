"""The robustness report regenerates from a small committed study sweep, and its ratios are
the paired medians recomputed from the runs' own replicate files."""

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from prr_experiments.reports.robustness import write_robustness_report
from prr_experiments.reports.robustness_analysis import compare
from prr_experiments.reports.robustness_findings import condition_table
from prr_experiments.reports.robustness_load import Comparison, comparisons, read_study

SWEEP = Path(__file__).parents[1] / "data" / "robustness-sweep"


def _replicates(arm: str, condition: str) -> pd.DataFrame:
    for job in sorted(SWEEP.iterdir()):
        config = yaml.safe_load((job / ".hydra" / "config.yaml").read_text())
        if config["study"]["arm"] == arm and config["study"]["condition"] == condition:
            return pd.read_parquet(job / "replicates.parquet").set_index("replicate")
    raise AssertionError(f"no job for {arm} on {condition}")


def test_comparisons_pair_each_as_arm_with_the_partners_of_its_gains():
    arms = ["adaptive_paper", "as_paper", "matched_paper", "pd_default", "as_tuned"]
    found = [(c.a, c.b, c.partner) for c in comparisons(arms)]
    assert found == [
        ("as_paper", "adaptive_paper", "plain adaptive"),
        ("as_paper", "matched_paper", "matched adaptive"),
        ("as_paper", "pd_default", "PD"),
        ("as_tuned", "pd_default", "PD"),
    ]


def test_report_regenerates_with_independently_recomputed_ratios(tmp_path):
    folder = write_robustness_report(SWEEP, name="robustness", out_root=tmp_path)
    markdown = (folder / "report.md").read_text()
    for heading in ("## Main finding", "## Forest plot", "## Conditions", "## Failed runs"):
        assert heading in markdown
    assert (folder / "forest.png").stat().st_size > 0
    ratios = pd.read_csv(folder / "ratios.csv")
    for partner in ("adaptive_paper", "matched_paper", "pd_default"):
        for condition in ("train_nominal", "train_step_leg1"):
            a = _replicates("as_paper", condition)["position_err_rms_mm"]
            b = _replicates(partner, condition)["position_err_rms_mm"]
            expected = float(np.median(np.abs(a) / np.abs(b.loc[a.index])))
            row = ratios[
                (ratios["comparison"] == f"as_paper / {partner}")
                & (ratios["cfg.study.condition"] == condition)
                & (ratios["metric"] == "position_err_rms_mm")
            ]
            assert len(row) == 1 and row["n"].iloc[0] == 3
            assert np.isclose(row["median_ratio"].iloc[0], expected, rtol=1e-12)
            assert row["ci_low"].iloc[0] <= expected <= row["ci_high"].iloc[0]


def test_condition_table_keeps_each_comparisons_probability(tmp_path):
    """Two comparisons with the same kind of partner (as two A-S arms against their own plain
    adaptive would be): each keeps its own P(better) column."""
    rows = read_study(SWEEP).rows
    results = {
        c: compare(rows, c)
        for c in (
            Comparison("as_paper", "adaptive_paper", "plain adaptive"),
            Comparison("as_paper", "matched_paper", "plain adaptive"),
        )
    }
    table = condition_table(results, "position_err_rms_mm", ["train_nominal", "train_step_leg1"])
    for comparison, result in results.items():
        summary = result.summaries["position_err_rms_mm"].set_index("cfg.study.condition")
        column = table[f"P(A-S better), {comparison.label}"].to_numpy()
        expected = summary.loc[["train_nominal", "train_step_leg1"], "p_improvement"].to_numpy()
        np.testing.assert_array_equal(column, expected)
