"""``prr-report`` never imports Optuna: it reads tuned results, it does not tune."""

import json
import shutil
import subprocess
import sys
from pathlib import Path

from prr_experiments.tuning.search_spaces import SEARCH_SPACES

COMMITTED_TUNED = Path(__file__).resolve().parents[2] / "reports" / "sync-benefit" / "tuned.json"

SCRIPT = """
import json, sys
from prr_experiments.cli import report
status = report.main(sys.argv[1:])
optuna = sorted(name for name in sys.modules if name.split(".")[0] == "optuna")
heavy = sorted(name for name in ("matplotlib", "scipy.stats") if name in sys.modules)
print(json.dumps({"status": status, "optuna": optuna, "heavy": heavy}))
"""


def _report_in_child(sweep_dir, tmp_path) -> dict:
    """``prr-report`` of ``sweep_dir`` into ``tmp_path/reports/r`` in a new process: its exit
    status and the modules of interest it imported."""
    process = subprocess.run(
        [sys.executable, "-c", SCRIPT, str(sweep_dir), "--name", "r"]
        + ["--out-root", str(tmp_path / "reports")],
        capture_output=True,
        text=True,
        cwd=tmp_path,
        timeout=300,
    )
    assert process.returncode == 0, process.stderr
    return json.loads(process.stdout.splitlines()[-1])


def test_a_report_with_tuned_gains_does_not_import_optuna(small_sweep, tmp_path):
    # The tuned-gains section (which flags gains at the edge of their search range) is where
    # the report once imported prr-tune, and with it Optuna: give the report one to show.
    report = tmp_path / "reports" / "r"
    report.mkdir(parents=True)
    # The committed gains with A-S's Gamma at the low end of today's range (the ranges have
    # been widened since that study, so its own gains are no longer at an edge).
    tuned = json.loads(COMMITTED_TUNED.read_text())
    tuned["as"]["gains"]["Gamma"] = SEARCH_SPACES["as"]["Gamma"][0]
    (report / "tuned.json").write_text(json.dumps(tuned))
    outcome = _report_in_child(small_sweep, tmp_path)
    assert (outcome["status"], outcome["optuna"]) == (0, [])
    markdown = (report / "report.md").read_text()
    assert "## Each controller at its best (tuned gains)" in markdown
    assert "At the edge of the search range" in markdown


LAYERS = """
import importlib, json, pkgutil, sys
import prr_experiments.reports as reports
for module in pkgutil.iter_modules(reports.__path__):
    importlib.import_module(f"prr_experiments.reports.{module.name}")
print(json.dumps(sorted(sys.modules)))
"""


def test_reports_never_import_what_runs_experiments():
    # Reports sit beside cli/, above experiment: they read files (and the config schema) but
    # run nothing; prr-paper-report's runs are handed in by its entry point in cli/.
    process = subprocess.run(
        [sys.executable, "-c", LAYERS], capture_output=True, text=True, timeout=300
    )
    assert process.returncode == 0, process.stderr
    modules = json.loads(process.stdout.splitlines()[-1])
    assert "prr_experiments.reports.paper" in modules  # every module was imported
    forbidden = ("prr_experiments.experiment", "prr_experiments.sim", "prr_experiments.cli")
    assert [m for m in modules if m.startswith(forbidden)] == []


def test_a_report_without_intervals_or_figures_imports_neither_matplotlib_nor_scipy_stats(
    sweep_copy, tmp_path
):
    """A sweep whose report pairs no runs and plots nothing (here the PD job alone): 1-2 s
    of imports the end of every such sweep no longer waits for."""
    for job in ("0", "1"):
        shutil.rmtree(sweep_copy / job)
    outcome = _report_in_child(sweep_copy, tmp_path)
    assert (outcome["status"], outcome["heavy"]) == (0, [])
    assert "pd" in (tmp_path / "reports" / "r" / "report.md").read_text()
