"""``prr-report`` on a sweep with broken job directories (SPEC 11): each is listed with its
cause, the rest of the sweep is reported, and the exit status says so."""

import json
import re

import pandas as pd
import pytest

from prr_experiments.cli.report import EXIT_BROKEN_RUNS, EXIT_NO_REPORT
from prr_experiments.reports.columns import config_key, swept_variables
from prr_experiments.reports.load import collect
from tests.reports.conftest import CONTROLLERS, run_report

BROKEN_JOB = "1"  # the plain-adaptive run of the small sweep


def _section(markdown: str, heading: str) -> str:
    return markdown.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]


def _truncate_metrics(job):
    text = (job / "metrics.json").read_text()
    (job / "metrics.json").write_text(text[: text.index('"x_err_rms_mm"') + 5])


def _edit_metrics(change):
    def corrupt(job):
        metrics = json.loads((job / "metrics.json").read_text())
        change(metrics)
        (job / "metrics.json").write_text(json.dumps(metrics))

    return corrupt


def _replace_by_directory(path):
    path.unlink()
    path.mkdir()


CORRUPTIONS = {
    "truncated metrics.json": (
        _truncate_metrics,
        r"metrics\.json is not valid JSON: Unterminated string starting at: line \d+ column \d+",
    ),
    "metrics.json not an object": (
        lambda job: (job / "metrics.json").write_text("[1, 2]\n"),
        r"metrics\.json is not a JSON object \(it holds a list\)",
    ),
    "metrics.json not UTF-8": (
        lambda job: (job / "metrics.json").write_bytes(b'{"status": "completed\xff"}'),
        r"metrics\.json is not UTF-8 text: invalid start byte at byte 21",
    ),
    "metrics.json without status": (
        _edit_metrics(lambda metrics: metrics.pop("status")),
        r"metrics\.json has no status \(a string\)",
    ),
    "completed run without a compared metric": (
        _edit_metrics(lambda metrics: metrics.pop("phi_err_max_deg")),
        r"metrics\.json of a completed run lacks phi_err_max_deg",
    ),
    "metric not a number": (
        _edit_metrics(lambda metrics: metrics.update(x_err_rms_mm="small")),
        r"metrics\.json: x_err_rms_mm = 'small' is not a number",
    ),
    "config.yaml not YAML": (
        lambda job: (job / ".hydra" / "config.yaml").write_text("controller: [as\nsim: 1\n"),
        r"\.hydra/config\.yaml is not valid YAML: expected ',' or '\]', but got ':' "
        r"at line 2 column 4",
    ),
    "config.yaml not a mapping": (
        lambda job: (job / ".hydra" / "config.yaml").write_text("- controller=as\n"),
        r"\.hydra/config\.yaml is not a YAML mapping \(it holds a list\)",
    ),
    "config.yaml missing beside metrics.json": (
        lambda job: (job / ".hydra" / "config.yaml").unlink(),
        r"\.hydra/config\.yaml is missing",
    ),
    "overrides.yaml unreadable": (
        # A directory in its place: unreadable even for root, unlike a chmod.
        lambda job: _replace_by_directory(job / ".hydra" / "overrides.yaml"),
        r"\.hydra/overrides\.yaml cannot be read: Is a directory",
    ),
    "overrides.yaml not a list": (
        lambda job: (job / ".hydra" / "overrides.yaml").write_text("controller: as\n"),
        r"\.hydra/overrides\.yaml is not a YAML list of overrides \(strings\)",
    ),
}


@pytest.mark.parametrize("corruption", CORRUPTIONS, ids=list(CORRUPTIONS))
def test_broken_run_is_listed_and_the_rest_reported(corruption, sweep_copy, tmp_path):
    corrupt, cause = CORRUPTIONS[corruption]
    job = sweep_copy / BROKEN_JOB
    corrupt(job)
    process = run_report(sweep_copy, tmp_path / "reports", "--name", "r")
    assert process.returncode == EXIT_BROKEN_RUNS, process.stderr
    # One stderr line naming the job directory and the cause.
    assert re.search(
        rf"^prr-report: broken run {re.escape(str(job))}: {cause}$", process.stderr, re.M
    )
    report = tmp_path / "reports" / "r"
    markdown = (report / "report.md").read_text()
    broken = _section(markdown, "Broken runs")
    assert re.search(rf"^\| {BROKEN_JOB} \| {cause} \| {re.escape(str(job))} \|$", broken, re.M)
    assert "**1 job directory cannot be read**" in _section(markdown, "Overview")
    # The healthy runs are reported normally; nothing of the broken one is analysed.
    summary = pd.read_csv(report / "summary.csv", dtype={"job": str})
    statuses = dict(zip(summary["job"], summary["status"], strict=True))
    assert statuses == {"0": "completed", BROKEN_JOB: "broken", "2": "completed"}
    healthy = summary[summary["status"] == "completed"]
    assert healthy["cfg.controller.name"].tolist() == ["as", "pd"]
    assert healthy["run_dir"].tolist() == [str(sweep_copy / "0"), str(sweep_copy / "2")]
    each_controller = _section(markdown, "Each controller")
    assert re.findall(r"^\| (as|adaptive|pd) \|", each_controller, re.M) == ["as", "pd"]
    assert "None: every readable run completed." in _section(markdown, "Failed and unfinished runs")


def test_every_run_broken_still_writes_the_report(sweep_copy, tmp_path):
    for job in sorted(sweep_copy.glob("[0-9]*")):
        _truncate_metrics(job)
    process = run_report(sweep_copy, tmp_path / "reports", "--name", "r")
    assert process.returncode == EXIT_BROKEN_RUNS
    lines = [line for line in process.stderr.splitlines() if "broken run" in line]
    assert [line.split(": ", 2)[1] for line in lines] == [
        f"broken run {sweep_copy / str(number)}" for number in range(len(CONTROLLERS))
    ]
    summary = pd.read_csv(tmp_path / "reports" / "r" / "summary.csv")
    assert summary["status"].tolist() == ["broken"] * len(CONTROLLERS)
    markdown = (tmp_path / "reports" / "r" / "report.md").read_text()
    assert f"{len(CONTROLLERS)} runs, {len(CONTROLLERS)} broken." in markdown


def test_job_caught_while_hydra_sets_it_up_is_unfinished_not_broken(
    small_sweep, sweep_copy, tmp_path
):
    # Hydra creates .hydra/ and opens config.yaml before writing it: a sweep killed (or still
    # running) at that instant leaves an empty config and no metrics.json.
    starting = sweep_copy / "3"
    (starting / ".hydra").mkdir(parents=True)
    (starting / ".hydra" / "config.yaml").write_text("")
    process = run_report(sweep_copy, tmp_path / "reports", "--name", "r")
    assert process.returncode == 0, process.stderr
    markdown = (tmp_path / "reports" / "r" / "report.md").read_text()
    assert "## Broken runs" not in markdown
    failures = _section(markdown, "Failed and unfinished runs")
    assert re.search(
        rf"^\| 3 \| unfinished \| no metrics.json and no config yet: .* \| {starting} \|$",
        failures,
        re.M,
    )
    # Its missing config does not make every config key look swept.
    healthy = swept_variables(collect(small_sweep).runs)
    line = re.search(r"^Swept variables: (.*)\.$", markdown, re.M).group(1)
    assert re.findall(r"`([^`]+)`", line) == [config_key(column) for column in healthy]
    summary = pd.read_csv(tmp_path / "reports" / "r" / "summary.csv")
    assert summary["status"].tolist() == ["completed", "completed", "completed", "unfinished"]


@pytest.mark.parametrize("layout", ["missing", "empty", "no job directory"])
def test_no_sweep_to_report_exits_2_naming_the_path(layout, tmp_path):
    sweep_dir = tmp_path / "sweep"
    if layout != "missing":
        sweep_dir.mkdir()
    if layout == "no job directory":
        (sweep_dir / "multirun.yaml").write_text("hydra: {}\n")
        (sweep_dir / "notes").mkdir()
    process = run_report(sweep_dir, tmp_path / "reports")
    assert process.returncode == EXIT_NO_REPORT
    assert process.stderr.startswith(f"prr-report: error: sweep directory {sweep_dir} ")
    assert not (tmp_path / "reports").exists()  # nothing that looks like a report


def test_unreadable_tuned_results_exit_2_naming_the_file(small_sweep, tmp_path):
    report = tmp_path / "reports" / "r"
    report.mkdir(parents=True)
    (report / "tuned.json").write_text('{"as": ')
    process = run_report(small_sweep, tmp_path / "reports", "--name", "r")
    assert process.returncode == EXIT_NO_REPORT
    assert f"prr-report: error: {report / 'tuned.json'} cannot be read as JSON: " in process.stderr
    assert not (report / "report.md").exists()


def test_help_documents_the_exit_statuses(tmp_path):
    process = run_report("--help", tmp_path, cwd=tmp_path)
    assert process.returncode == 0
    statuses = re.findall(r"^  (\d)  (.*)$", process.stdout, re.M)
    assert [int(code) for code, _ in statuses] == [0, EXIT_BROKEN_RUNS, EXIT_NO_REPORT]
    assert "broken" in statuses[1][1] and "no report" in statuses[2][1]
