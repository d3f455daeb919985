"""The synchronization-family report's numbers from replicate rows with known ratios: which
sweep is a family sweep, the paired ratios per condition and pooled, the coupling's share, the
answer's sentences, old sweeps without the family's metrics, and failed replicates."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from prr_experiments.reports.columns import CONTROLLER_COLUMN
from prr_experiments.reports.family import build_sections, write_family_report
from prr_experiments.reports.family_analysis import (
    OVERALL,
    Comparison,
    Family,
    FamilyError,
    by_condition,
    compare_family,
    comparisons,
    condition_counts,
    family_of,
    is_family,
)
from prr_experiments.reports.family_text import answer, intervals
from prr_experiments.reports.render import render_markdown
from prr_experiments.reports.robustness_load import ARM, CONDITION

CONDITIONS = ("train_nominal", "train_step_leg1", "paper_move")
CONTROLLERS = ("as", "as_diagonal", "cross_coupled", "cross_coupled_diagonal")
#: The factor of each controller's errors on a condition (the known answer of every ratio).
FACTORS = {
    "as": {"train_nominal": 1.0, "train_step_leg1": 1.0, "paper_move": 1.0},
    "as_diagonal": {"train_nominal": 1.0, "train_step_leg1": 1.25, "paper_move": 1.0},
    "cross_coupled": {"train_nominal": 0.5, "train_step_leg1": 0.8, "paper_move": 2.0},
    "cross_coupled_diagonal": {"train_nominal": 1.0, "train_step_leg1": 1.0, "paper_move": 1.0},
}
METRIC_NAMES = ("position_err_rms_mm", "contour_err_rms_mm", "leg_sync_err_rms_mm")
REPLICATES = 6


def _family(recorded=METRIC_NAMES, fail=None) -> Family:
    """Replicate rows with errors ``base * factor * (1 + noise)``: the noise is the same for
    every controller except a 1e-5 wobble, so each ratio is its factors' ratio to 1e-5. ``fail``:
    a (controller, condition, replicate) that diverged."""
    rng = np.random.default_rng(4)
    base = {c: rng.uniform(0.1, 2.0, REPLICATES) for c in CONDITIONS}
    rows, runs = [], []
    for job, (condition, controller) in enumerate((c, k) for c in CONDITIONS for k in CONTROLLERS):
        status = "completed"
        for r in range(REPLICATES):
            failed = fail == (controller, condition, r)
            status = "diverged" if failed else status
            row = {
                CONDITION: condition,
                CONTROLLER_COLUMN: controller,
                "job": str(job),
                "run_dir": f"/sweep/{job}",
                "replicate": r,
                "sensor_seed": r,
                "status": "diverged" if failed else "completed",
                "reason": "diverged at t = 0.01 s" if failed else "",
                "coupling_share": 0.0 if "diagonal" in controller else 0.03 * (1 + r),
            }
            wobble = 1 + 1e-5 * rng.uniform(-1, 1)
            for m, name in enumerate(recorded):
                row[name] = base[condition][r] * (m + 1) * FACTORS[controller][condition] * wobble
            rows.append(row)
        runs.append({CONDITION: condition, CONTROLLER_COLUMN: controller, "job": str(job),
                     "run_dir": f"/sweep/{job}", "status": status})  # fmt: skip
    return Family(Path("/sweep"), pd.DataFrame(runs), pd.DataFrame(rows))


def _summary(results, a, b, metric):
    comparison = next(c for c in results if (c.a, c.b) == (a, b))
    return results[comparison].summaries[metric].set_index(CONDITION), results[comparison]


def test_a_family_sweep_is_told_from_a_study_and_a_plain_sweep():
    runs = _family().runs
    assert is_family(runs)
    assert not is_family(runs.assign(**{ARM: "as_paper"}))  # a robustness study
    assert not is_family(runs.drop(columns=[CONDITION]))  # a plain sweep
    alone = runs[runs[CONTROLLER_COLUMN].isin(["as", "cross_coupled"])]
    assert not is_family(alone)  # no law with its partner
    with pytest.raises(FamilyError, match="not a synchronization-family sweep"):
        family_of(Path("/sweep"), alone)


def test_each_law_meets_its_partner_and_every_controller_meets_as():
    found = [(c.a, c.b, c.kind) for c in comparisons(list(CONTROLLERS) + ["pd"])]
    assert found == [
        ("as", "as_diagonal", "partner"),
        ("cross_coupled", "cross_coupled_diagonal", "partner"),
        ("as_diagonal", "as", "A-S"),
        ("cross_coupled", "as", "A-S"),
        ("cross_coupled_diagonal", "as", "A-S"),
        ("pd", "as", "A-S"),
    ]


def test_ratios_are_the_known_factors_per_condition_and_pooled():
    family = _family()
    results = compare_family(family)
    for metric in METRIC_NAMES:
        summary, result = _summary(results, "cross_coupled", "cross_coupled_diagonal", metric)
        for condition in CONDITIONS:
            row = summary.loc[condition]
            assert row["n"] == REPLICATES
            assert row["median_ratio"] == pytest.approx(
                FACTORS["cross_coupled"][condition], rel=3e-5
            )
            assert row["ci_low"] <= row["median_ratio"] <= row["ci_high"]
        pooled = result.pairs
        ratios = pooled[f"{metric}_a"] / pooled[f"{metric}_b"]
        assert summary.loc[OVERALL, "n"] == REPLICATES * len(CONDITIONS)
        assert summary.loc[OVERALL, "median_ratio"] == pytest.approx(np.median(ratios), rel=1e-12)
    # 0.5 and 0.8 are better, 2.0 worse: the intervals (a 1e-5 wobble) exclude 1.
    counts = condition_counts(result, "position_err_rms_mm")
    assert counts == {"defined": 3, "better": 2, "worse": 1, "same": 0}
    summary, _ = _summary(results, "cross_coupled", "as", "position_err_rms_mm")
    assert summary.loc["train_step_leg1", "median_ratio"] == pytest.approx(0.8, rel=3e-5)


def test_the_answer_says_who_beats_its_partner_where_and_by_how_much():
    lines = answer(compare_family(_family()))
    assert lines[0].startswith(
        "Pooled over the conditions, coupling the legs changes the task-space error by "
        "-0.0 % (as), -20.0 % (cross_coupled)"
    )
    assert "the largest gain is cross_coupled's, 20.0 % smaller (0.8000 [" in lines[0]
    law = next(line for line in lines if line.startswith("- **cross_coupled against"))
    assert "better in 2, worse in 1 and not distinguishable in 0 of 3 conditions" in law
    assert (
        "largest gain train_nominal (-50.0 %)" in law
        and "largest loss paper_move (+100.0 %)" in law
    )
    paper = next(line for line in lines if line.startswith("- **as against"))
    assert "largest gain train_step_leg1 (-20.0 %)" in paper
    at = lines.index("Against A-S, pooled over the conditions:")
    assert [line.split(":")[0] for line in lines[at + 1 :]] == [
        "- as_diagonal / A-S",
        "- cross_coupled / A-S",
        "- cross_coupled_diagonal / A-S",
    ]
    assert "leg synchronization error |L e| 20.0 % smaller (0.8000 [" in lines[at + 2]


def test_coupling_share_is_the_median_over_the_replicates():
    table = by_condition(_family(), "coupling_share").set_index("condition")
    assert table.loc["train_nominal", "cross_coupled"] == pytest.approx(0.03 * 3.5)
    assert OVERALL not in table.index
    pooled = by_condition(_family(), "coupling_share", pooled=True).set_index("condition")
    assert pooled.loc[OVERALL, "as_diagonal"] == 0.0
    assert pooled.loc[OVERALL, "cross_coupled"] == pytest.approx(0.03 * 3.5)


def test_an_old_sweep_without_the_family_metrics_says_not_recorded(tmp_path):
    family = _family(recorded=("position_err_rms_mm",))
    family = Family(family.sweep_dir, family.runs, family.rows.drop(columns=["coupling_share"]))
    results = compare_family(family)
    assert all(set(r.summaries) == {"position_err_rms_mm"} for r in results.values())
    markdown = render_markdown("t", build_sections(family, results, tmp_path))
    assert "`contour_err_rms_mm`: not recorded." in markdown
    assert "`coupling_share`: not recorded." in markdown
    assert (
        "Contour error not recorded; leg synchronization error |L e| not recorded" in markdown
    )  # in the answer


def test_a_failed_replicate_is_listed_and_its_pairs_excluded(tmp_path):
    family = _family(fail=("cross_coupled", "paper_move", 2))
    results = compare_family(family)
    summary, result = _summary(
        results, "cross_coupled", "cross_coupled_diagonal", "position_err_rms_mm"
    )
    assert summary.loc["paper_move", "n"] == REPLICATES - 1
    assert list(result.excluded["reason"]) == ["A diverged: diverged at t = 0.01 s"]
    folder = write_family_report(family, tmp_path / "sync-family")
    markdown = (folder / "report.md").read_text()
    assert "1 runs did not complete every replicate; 2 pairs were excluded" in markdown
    ratios = pd.read_csv(folder / "ratios.csv")
    assert set(ratios["kind"]) == {"partner", "A-S"}
    assert (folder / "forest-position_err_rms_mm.png").stat().st_size > 0
    assert (folder / "report.html").read_text().count("data:image/png") == 3


def test_comparison_labels():
    assert Comparison("contouring", "contouring_diagonal", "partner").label == (
        "contouring / contouring_diagonal"
    )


def test_a_sweep_report_of_runs_without_the_family_metrics_says_not_recorded(
    small_sweep, sweep_copy, tmp_path
):
    """A sweep made before the family's metrics (their keys removed from every metrics.json)
    still reports, and says what it lacks; a sweep of today has them in its per-controller
    table."""
    import json

    from prr_experiments.reports.sweep import write_sweep_report

    for path in Path(sweep_copy).glob("*/metrics.json"):
        metrics = json.loads(path.read_text())
        stripped = {
            k: v
            for k, v in metrics.items()
            if not k.startswith(("contour", "leg_sync", "coupling", "feedback_force"))
        }
        path.write_text(json.dumps(stripped))
    folder = write_sweep_report(sweep_copy, "old", tmp_path).report_dir
    markdown = (folder / "report.md").read_text()
    assert (
        "Not recorded in these runs (made before issue 24): `contour_err_rms_mm`, "
        "`leg_sync_err_rms_mm`, `coupling_share`." in markdown
    )
    assert "| coupling_share |" not in markdown
    fresh = (write_sweep_report(small_sweep, "new", tmp_path).report_dir / "report.md").read_text()
    assert "Not recorded in these runs" not in fresh
    assert "| leg_sync_err_rms_mm | coupling_share |" in fresh


def test_the_intervals_say_whether_replicates_are_robots_or_only_sensor_noise():
    family = _family()
    fixed = intervals(family)
    assert "sensor seeds 0-5" in fixed and "one robot per condition" in fixed
    assert f"'{OVERALL}'" in fixed
    rows = family.rows.assign(robot_seed=7000 + family.rows["replicate"])
    population = intervals(Family(family.sweep_dir, family.runs, rows))
    assert "robot seeds 7000-7005" in population and "sensor seeds 0-5" in population
    assert "variation over robots" in population and "one robot per condition" not in population
