"""Reports regenerate byte for byte: the same sweep gives the same files every time, and the
small committed study gives the committed pages (a refactor of the report code changes no
number and no word of them)."""

import filecmp
import shutil
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from prr_experiments.cli.report import EXIT_NO_REPORT
from prr_experiments.cli.report import main as prr_report
from prr_experiments.reports.robustness import write_robustness_report
from prr_experiments.reports.sweep import write_sweep_report

REPO = Path(__file__).resolve().parents[2]
#: The small committed study sweep, relative to the repository (the report names it).
STUDY = Path("tests/data/robustness-sweep")
#: Its report, as the report code wrote it before the one-pipeline refactor (issue 22). A
#: deliberate change of the report's text or numbers regenerates it with
#: ``write_robustness_report(STUDY, STUDY, "small", <out>)`` run from the repository root.
EXPECTED = Path(__file__).parent / "data" / "robustness-small"


def _same_files(first: Path, second: Path) -> None:
    names = sorted(path.name for path in first.iterdir())
    assert names == sorted(path.name for path in second.iterdir())
    match, mismatch, errors = filecmp.cmpfiles(first, second, names, shallow=False)
    assert (mismatch, errors) == ([], []), f"differ between two builds: {mismatch + errors}"


def test_the_small_study_report_is_the_committed_one(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    folder = write_robustness_report(STUDY, STUDY, "small", tmp_path)
    plt.close("all")
    for name in ("report.md", "ratios.csv"):
        assert (folder / name).read_bytes() == (EXPECTED / name).read_bytes(), name


def test_a_study_report_built_twice_is_the_same_bytes(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    first = write_robustness_report(STUDY, STUDY, "r", tmp_path / "first")
    second = write_robustness_report(STUDY, STUDY, "r", tmp_path / "second")
    plt.close("all")
    _same_files(first, second)


def test_a_sweep_report_built_twice_is_the_same_bytes(small_sweep, tmp_path):
    first = write_sweep_report(small_sweep, "r", tmp_path / "first").report_dir
    second = write_sweep_report(small_sweep, "r", tmp_path / "second").report_dir
    plt.close("all")
    _same_files(first, second)
    assert {"report.md", "report.html", "summary.csv", "summary.parquet"} <= {
        path.name for path in first.iterdir()
    }


def test_prr_report_regenerates_a_study_report_with_its_training_sweep(tmp_path, monkeypatch):
    monkeypatch.chdir(REPO)
    out = tmp_path / "reports"
    assert (
        prr_report(
            [str(STUDY), "--name", "robustness", "--train", str(STUDY)] + ["--out-root", str(out)]
        )
        == 0
    )
    plt.close("all")
    markdown = (out / "robustness" / "report.md").read_text()
    # The expected report was made with the same sweep as its training sweep: the same page.
    assert (
        markdown.replace("# Robustness study: robustness", "# Robustness study: small")
        == (EXPECTED / "report.md").read_text()
    )
    assert "## Training vs held-out conditions" in markdown


def test_a_missing_training_sweep_writes_no_report(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(REPO)
    out = tmp_path / "reports"
    missing = tmp_path / "no-such-sweep"
    status = prr_report([str(STUDY), "--train", str(missing), "--out-root", str(out)])
    assert status == EXIT_NO_REPORT
    assert capsys.readouterr().err == (
        f"prr-report: error: sweep directory {missing} does not exist\n"
    )
    assert not out.exists()


def test_a_study_with_a_job_missing_is_reported_with_its_pairs_excluded(tmp_path, monkeypatch):
    """Issue 26: a job of one arm missing (a sweep stopped before it started) used to stop
    prr-report with a pairing traceback; its partners' replicates are excluded pairs."""
    sweep = tmp_path / "sweep"
    shutil.copytree(REPO / STUDY, sweep)
    shutil.rmtree(sweep / "5")  # adaptive_paper on the second condition
    out = tmp_path / "reports"
    assert prr_report([str(sweep), "--name", "gap", "--out-root", str(out)]) == 0
    plt.close("all")
    markdown = (out / "gap" / "report.md").read_text()
    replicates = len(pd.read_parquet(sweep / "4" / "replicates.parquet"))
    assert (
        f"0 runs did not complete; {replicates} pairs were excluded because one side failed or "
        "is missing from the sweep"
    ) in markdown
