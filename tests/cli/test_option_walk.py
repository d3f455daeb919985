"""Every option of prr-tune, prr-report, prr-bench and prr-warm, tried with values a user could
type by mistake (as ``tests/config/test_schema_walk.py`` walks the config's keys).

Each case ends in one of two ways: refused before any work with exit status 2 and one line
naming the option, the value and what is allowed (no traceback), or accepted, and then it is
listed in ``ACCEPTED`` with the reason it is fine: nothing passes unnoticed. The work after
the command line is replaced by a stop (:class:`Reached`) so that no case tunes, benchmarks or
reports; what each tool checks before that point runs for real.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import optuna
import pytest

from prr_experiments.bench import run as bench_run
from prr_experiments.cli import report as report_cli
from prr_experiments.cli import tune as tune_cli
from prr_experiments.cli import warm as warm_cli
from prr_experiments.reports.jobs import job_dirs

BAD = ("nan", "inf", "-1", "0", "abc", "{missing}", "{file}")


class Reached(Exception):
    """The tool got past its checks to its work."""


def _stop(*args, **kwargs):
    raise Reached


#: tool -> (its main, the arguments every case adds, option -> "flag" or "positional").
TOOLS = {
    "prr-tune": (
        tune_cli.main,
        ["--controller", "pd", "--storage", "sqlite:///{tmp}/walk.db"],
        [
            "--trials",
            "--storage",
            "--study",
            "--objective",
            "--torque-limit",
            "--seed",
            "--report",
            "--slurm-workers",
            "--slurm-partition",
            "--slurm-timeout-min",
            "--slurm-poll-s",
            "--controller",
            "--experiment",
            "--condition",
            "--reference",
            "overrides",
        ],
    ),
    "prr-report": (
        report_cli.main,
        ["{sweep}"],
        ["sweep_dir", "--name", "--out-root", "--train"],
    ),
    "prr-bench": (
        bench_run.main,
        [],
        ["--json", "--sweep-runs", "--sweeper", "--study-launcher", "--study-dir"],
    ),
}

#: (tool, option, value) that are accepted, with why that is right.
ACCEPTED = {
    # Free names: any text is a valid study name or SLURM partition (SLURM checks the latter).
    **{("prr-tune", "--study", v): "a name" for v in BAD},
    **{("prr-tune", "--slurm-partition", v): "a name" for v in BAD},
    # Integers in range; inf is "no limit".
    ("prr-tune", "--seed", "0"): "a seed",
    ("prr-tune", "--slurm-workers", "0"): "0: trials run here",
    ("prr-tune", "--torque-limit", "inf"): "no limit",
    # Folders that will be created, or files that a new SQLite database or report may take.
    **{("prr-tune", "--report", v): "a folder to create" for v in BAD if v != "{file}"},
    ("prr-tune", "--storage", "sqlite:///{missing}"): "a new database (folder created)",
    ("prr-tune", "--storage", "sqlite:///{empty}"): "an empty file is a new SQLite database",
    ("prr-report", "--name", "nan"): "a folder name",
    ("prr-report", "--name", "inf"): "a folder name",
    ("prr-report", "--name", "-1"): "a folder name",
    ("prr-report", "--name", "0"): "a folder name",
    ("prr-report", "--name", "abc"): "a folder name",
    **{("prr-report", "--out-root", v): "a folder to create" for v in BAD if v != "{file}"},
    **{("prr-bench", "--json", v): "a file to write" for v in BAD},
    **{("prr-bench", "--study-dir", v): "a folder to create" for v in BAD if v != "{file}"},
}


def _values(option: str) -> tuple[str, ...]:
    if option == "--storage":
        return (*BAD, "sqlite:///{missing}", "sqlite:///{file}", "sqlite:///{empty}")
    return BAD


def _cases():
    for tool, (_, _, options) in TOOLS.items():
        for option in options:
            for value in _values(option):
                yield tool, option, value


def _argv(tool: str, option: str, value: str, paths: dict) -> list[str]:
    _, base, _ = TOOLS[tool]
    base = [part.format(**paths) for part in base]
    value = value.format(**paths)
    if option == "sweep_dir":
        return [value]
    if option == "overrides":
        return [*base, value]
    if option == "--controller":
        return ["--controller", value, *base[2:]]
    if option == "--storage":
        return ["--controller", "pd", "--storage", value]
    return [*base, option, value]


@pytest.fixture
def paths(tmp_path):
    (tmp_path / "a-file.txt").write_text("not a folder, not a database\n")
    (tmp_path / "empty.db").write_text("")
    sweep = tmp_path / "sweep" / "0"
    sweep.mkdir(parents=True)
    (sweep / "metrics.json").write_text('{"status": "completed"}')
    return {
        "tmp": str(tmp_path),
        "missing": str(tmp_path / "no" / "such"),
        "file": str(tmp_path / "a-file.txt"),
        "empty": str(tmp_path / "empty.db"),
        "sweep": str(tmp_path / "sweep"),
    }


def _reports_stop(sweep_dir, name, out_root, train=None):
    """prr-report's work after its own checks of the sweep directories (as it reads them)."""
    for folder in (sweep_dir, train):
        if folder is not None:
            job_dirs(folder)
    raise Reached


@pytest.fixture
def stopped(monkeypatch):
    """Each tool's work replaced by :func:`_stop`, after everything it checks first."""
    monkeypatch.setattr(optuna, "create_study", _stop)  # prr-tune: checks, then the study
    monkeypatch.setattr(report_cli, "write_sweep_report", _reports_stop)
    monkeypatch.setattr(bench_run, "_paper_setup", _stop)


@pytest.mark.parametrize(("tool", "option", "value"), list(_cases()))
def test_every_option_refuses_or_takes_every_bad_value(tool, option, value, paths, stopped, capsys):
    main = TOOLS[tool][0]
    argv = _argv(tool, option, value, paths)
    typed = value.format(**paths)
    try:
        status = main(argv)
    except Reached:
        assert (tool, option, value) in ACCEPTED, f"{tool} {argv} was taken"
        return
    except SystemExit as stop:
        status = stop.code
    message = capsys.readouterr().err
    assert (tool, option, value) not in ACCEPTED, (argv, message)
    assert status == 2, (argv, status, message)
    assert "Traceback" not in message
    line = message.strip().splitlines()[-1]
    assert line.startswith(f"{tool}: error: "), line
    # A positional option is named by what it is: the sweep directory, the overrides.
    name = {"sweep_dir": "sweep directory"}.get(option, option)
    named = name in line or name.removeprefix("--") in line or "sweep directory" in line
    assert named, (argv, line)
    shown = typed.removeprefix("sqlite:///")
    assert shown in line or repr(shown) in line or "expected one argument" in line, (argv, line)
    allowed = ("allowed", "choose from", "does not exist", "is a file", "expected one argument")
    assert any(word in line for word in allowed), (argv, line)


def test_prr_warm_takes_no_option_and_says_so(capsys):
    for argument in ("nan", "--trials", "-1"):
        with pytest.raises(SystemExit) as stop:
            warm_cli.main([argument])
        assert stop.value.code == 2
        line = capsys.readouterr().err.strip().splitlines()[-1]
        assert line == f"prr-warm: error: unrecognized arguments: {argument}", line


def test_the_torque_limit_is_refused_before_any_trial_through_the_real_cli(tmp_path):
    process = subprocess.run(
        [str(Path(sys.executable).parent / "prr-tune"), "--controller", "as"]
        + ["--torque-limit", "-1", "--storage", f"sqlite:///{tmp_path}/t.db"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert process.returncode == 2
    assert process.stderr.strip().splitlines()[-1] == (
        "prr-tune: error: argument --torque-limit: -1 is not allowed: a number in (0, inf] "
        "(N*m; inf: no limit)"
    )
    assert not (tmp_path / "t.db").exists()


@pytest.mark.parametrize("name", ["a/b", "../x", "..", ".", "/tmp/x", "a\\b", ""])
def test_a_report_name_never_leaves_the_out_root(name, paths, stopped, capsys):
    with pytest.raises(SystemExit) as stop:
        report_cli.main([paths["sweep"], "--name", name])
    assert stop.value.code == 2
    assert capsys.readouterr().err.strip().splitlines()[-1] == (
        f"prr-report: error: argument --name: {name!r} is not allowed: one folder name (no '/' "
        "or '\\', not '', '.' or '..'), the report's folder inside --out-root"
    )
