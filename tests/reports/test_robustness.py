"""The robustness report regenerates from a small committed study sweep, and its ratios are
the paired medians recomputed from the runs' own replicate files."""

from pathlib import Path

import numpy as np
import pandas as pd
import yaml

from prr_experiments.reports.robustness import write_robustness_report
from prr_experiments.reports.robustness_analysis import compare
from prr_experiments.reports.robustness_figures import median_log_ratios
from prr_experiments.reports.robustness_findings import condition_table
from prr_experiments.reports.robustness_load import (
    ADAPTIVE,
    COUPLING,
    PD_PARTNER,
    Comparison,
    baseline_comparisons,
    comparisons,
    read_study,
)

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
        ("as_paper", "matched_paper", "matched adaptive"),
        ("as_paper", "adaptive_paper", "plain adaptive"),
        ("as_paper", "pd_default", "PD"),
        ("as_tuned", "pd_default", "PD"),
    ]


def test_comparisons_of_the_population_study_by_question():
    # The 16 arms of the population study (issue 25): each synchronizing law against its
    # diagonal partner of the same gains, A-S against plain adaptive and PD, and every tuned
    # arm against tuned PD, A-S's only once.
    laws = ["as", "adaptive", "matched", "pd", "cross_coupled", "cross_coupled_diagonal"]
    laws += ["contouring", "contouring_diagonal"]
    paper = ["as_paper", "adaptive_paper", "matched_paper"]
    paper += [f"{law}_default" for law in laws[3:]]
    found = comparisons(paper + [f"{law}_tuned" for law in laws])
    by_question = {}
    for c in found:
        by_question.setdefault(c.question, []).append(c.label)
    assert by_question[COUPLING] == [
        "as_paper / matched_paper",
        "as_tuned / matched_tuned",
        "cross_coupled_default / cross_coupled_diagonal_default",
        "cross_coupled_tuned / cross_coupled_diagonal_tuned",
        "contouring_default / contouring_diagonal_default",
        "contouring_tuned / contouring_diagonal_tuned",
    ]
    assert by_question[PD_PARTNER] == ["as_paper / pd_default", "as_tuned / pd_tuned"]
    best = baseline_comparisons(found)
    assert sorted(c.a for c in best) == sorted(f"{law}_tuned" for law in laws if law != "pd")
    assert len(found) == len({(c.a, c.b) for c in found}) == 16


def test_report_regenerates_with_independently_recomputed_ratios(tmp_path):
    folder = write_robustness_report(SWEEP, name="robustness", out_root=tmp_path)
    markdown = (folder / "report.md").read_text()
    headings = ["## Answer", "## Overall", "## Per comparison", "## Forest plots"]
    headings += ["## Per condition", "## Conditions", "## Failed runs"]
    places = [markdown.index(heading) for heading in headings]
    assert places == sorted(places)  # the answer first, the tables after
    assert markdown.index("(heatmap.png)") < places[1]
    for name in ("forest.png", "forest-overall.png", "heatmap.png"):
        assert (folder / name).stat().st_size > 0
    overall = pd.read_csv(folder / "overall.csv")
    row = overall[overall["comparison"] == "as_paper / matched_paper"].iloc[0]
    assert (row["conditions"], row["pairs"]) == (2, 6)
    assert row["low"] <= row["typical_ratio"] <= row["high"]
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
        column = table[f"P(first better), {comparison.label}"].to_numpy()
        expected = summary.loc[["train_nominal", "train_step_leg1"], "p_improvement"].to_numpy()
        np.testing.assert_array_equal(column, expected)


def test_heatmap_cells_are_the_per_condition_medians_and_marks():
    rows = read_study(SWEEP).rows
    results = {c: compare(rows, c) for c in comparisons(sorted(rows["cfg.study.arm"].unique()))}
    order = ["train_nominal", "train_step_leg1"]
    logs, differs = median_log_ratios(results, order)
    # PD at default gains is in the tables only; the others' cells are log(median ratio).
    assert list(logs.columns) == ["as_paper / diagonal", "as_paper / adaptive_paper"]
    summary = results[Comparison("as_paper", "adaptive_paper", "plain adaptive", ADAPTIVE)]
    medians = summary.summaries["position_err_rms_mm"].set_index("cfg.study.condition")
    np.testing.assert_array_equal(
        logs["as_paper / adaptive_paper"], np.log(medians.loc[order, "median_ratio"])
    )
    np.testing.assert_array_equal(
        differs["as_paper / adaptive_paper"], medians.loc[order, "differs"].astype(bool)
    )


def test_the_replicate_table_is_every_jobs_replicates(tmp_path):
    """``replicates.parquet`` beside the report: one row per (condition, arm, replicate), its
    metrics those of the job's own replicate file."""
    folder = write_robustness_report(SWEEP, name="robustness", out_root=tmp_path)
    table = pd.read_parquet(folder / "replicates.parquet")
    keys = ["cfg.study.condition", "cfg.study.arm", "replicate"]
    assert not table.duplicated(keys).any()
    jobs = [job for job in SWEEP.iterdir() if (job / "replicates.parquet").exists()]
    assert len(table) == sum(len(pd.read_parquet(job / "replicates.parquet")) for job in jobs)
    own = _replicates("as_paper", "train_nominal")
    rows = table[(table["cfg.study.arm"] == "as_paper")]
    rows = rows[rows["cfg.study.condition"] == "train_nominal"].set_index("replicate")
    for metric in ("position_err_rms_mm", "sync_err_rms_mm_s"):
        np.testing.assert_array_equal(rows[metric], own.loc[rows.index, metric])
    np.testing.assert_array_equal(rows["sensor_seed"], own.loc[rows.index, "sensor_seed"])
