"""Issue 26: what happens when the world breaks a run, through the real command lines.

A joblib worker killed mid-sweep, Ctrl-C during a sweep and during prr-tune, an output folder
that cannot be written, a disk that fills up (a file size limit, ``RLIMIT_FSIZE``, in the
child: making a small filesystem needs root privileges a test cannot assume), two prr-tune
processes on one SQLite study, two reports of one name written at once. In every case the
finished work is kept, nothing unfinished looks finished (``metrics.json`` is written last
and atomically), the message names what broke without a traceback, and resuming continues.
"""

from __future__ import annotations

import json
import os
import resource
import shutil
import signal
import sqlite3
import subprocess
import time
from collections.abc import Callable
from contextlib import closing
from pathlib import Path

import optuna
import pytest

from tests.cli.conftest import BIN, run_cli

METRICS = "metrics.json"
#: Jobs 0 and 1 end within seconds, job 2 (30 replicates of 1 s) runs for many more.
UNEVEN = ["sim.replicates=1,2,30", "sim.duration=1", "output.timeseries=false"]


def _start(program: str, args: list[str], cwd: Path) -> subprocess.Popen:
    """``program`` in a session of its own, as a terminal runs it (Ctrl-C reaches the group)."""
    return subprocess.Popen(
        [str(BIN / program), *args],
        cwd=cwd,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def _wait_for(condition: Callable[[], bool], process: subprocess.Popen, timeout=900.0) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        if process.poll() is not None:
            raise AssertionError(f"ended before the fault: {process.communicate()}")
        assert time.monotonic() < deadline, "the run never reached the fault"
        time.sleep(0.2)


def _cpu_ticks(pid: int) -> int:
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return int(fields[11]) + int(fields[12])  # utime + stime


def _busy_worker(parent: int) -> int:
    """The joblib worker of ``parent`` that is computing (the others wait for work)."""
    workers = []
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                stat = (entry / "stat").read_text()
                command = (entry / "cmdline").read_bytes()
            except OSError:
                continue
            if int(stat.rsplit(")", 1)[1].split()[1]) == parent and b"LokyProcess" in command:
                workers.append(int(entry.name))
    before = {pid: _cpu_ticks(pid) for pid in workers}
    time.sleep(1.0)
    return max(workers, key=lambda pid: _cpu_ticks(pid) - before[pid])


def _finished(sweep: Path) -> dict[str, dict]:
    return {path.parent.name: json.loads(path.read_text()) for path in sweep.glob(f"*/{METRICS}")}


def _sweep_args(tmp_path: Path, name: str) -> list[str]:
    return [
        "--multirun",
        "hydra/launcher=joblib",
        "hydra.launcher.n_jobs=2",
        *UNEVEN,
        f"hydra.sweep.dir={tmp_path}/sweep",
        f"report.out_root={tmp_path}/reports",
        f"report.name={name}",
    ]


def _resume_runs_only_the_missing(tmp_path: Path, args: list[str], kept: set[str]) -> None:
    sweep = tmp_path / "sweep"
    stamps = {job: (sweep / job / METRICS).stat().st_mtime_ns for job in kept}
    resumed = run_cli([*args, "resume=true"], tmp_path, timeout=1200)
    assert resumed.returncode == 0, resumed.stderr
    for job in kept:
        assert f"job {job}: finished before (completed), skipped" in resumed.stdout
        assert (sweep / job / METRICS).stat().st_mtime_ns == stamps[job]
    finished = _finished(sweep)
    assert sorted(finished) == ["0", "1", "2"]
    assert {m["status"] for m in finished.values()} == {"completed"}


@pytest.mark.slow
def test_a_killed_joblib_worker_keeps_the_finished_jobs_and_resume_runs_the_rest(tmp_path):
    args = _sweep_args(tmp_path, "killed")
    sweep = tmp_path / "sweep"
    process = _start("prr-run", args, tmp_path)
    _wait_for(
        lambda: {"0", "1"} <= set(_finished(sweep)) and (sweep / "2" / ".hydra").exists(),
        process,
    )
    os.kill(_busy_worker(process.pid), signal.SIGKILL)
    out, err = process.communicate(timeout=600)
    assert process.returncode == 1, (out, err)
    assert "Traceback" not in err
    assert "prr-run: error: A worker process managed by the executor was unexpectedly " in err
    assert "terminated; the sweep stops here" in err
    assert (
        f"prr-run: 1 of the sweep's jobs did not finish (the report lists them); rerun the same "
        f"command with hydra.sweep.dir={sweep} resume=true to run only those"
    ) in err
    assert sorted(_finished(sweep)) == ["0", "1"]
    report = (tmp_path / "reports" / "killed" / "report.md").read_text()
    assert "| 2 | unfinished | no metrics.json: the job was interrupted" in report
    _resume_runs_only_the_missing(tmp_path, args, {"0", "1"})


@pytest.mark.slow
def test_ctrl_c_ends_a_sweep_within_5_s_and_resume_continues_it(tmp_path):
    args = _sweep_args(tmp_path, "interrupted")
    sweep = tmp_path / "sweep"
    process = _start("prr-run", args, tmp_path)
    _wait_for(lambda: "0" in _finished(sweep) and (sweep / "2" / ".hydra").exists(), process)
    os.killpg(process.pid, signal.SIGINT)
    sent = time.monotonic()
    out, err = process.communicate(timeout=60)
    assert time.monotonic() - sent < 5.0
    assert process.returncode == 130, (out, err)
    assert "Traceback" not in err and "KeyboardInterrupt" not in err
    assert "prr-run: interrupted; finished runs are kept" in err
    assert "hydra.sweep.dir=<its directory, printed at its start> resume=true" in err
    assert f"prr-run: sweep of 3 runs in {sweep}" in out
    # Nothing half-written looks finished: job 2 has no metrics.json, no temporary is left.
    finished = _finished(sweep)
    assert "2" not in finished and {m["status"] for m in finished.values()} == {"completed"}
    assert not list(sweep.rglob("*.tmp"))
    _resume_runs_only_the_missing(tmp_path, args, set(finished))


def _trials(storage: str) -> dict[str, list[optuna.trial.FrozenTrial]]:
    return {
        summary.study_name: optuna.load_study(study_name=summary.study_name, storage=storage).trials
        for summary in optuna.get_all_study_summaries(storage)
    }


def _complete(trials) -> list[optuna.trial.FrozenTrial]:
    return [t for t in trials if t.state == optuna.trial.TrialState.COMPLETE]


TUNE = ["--controller", "pd", "sim.duration=0.2"]


@pytest.mark.slow
def test_ctrl_c_ends_prr_tune_within_5_s_and_the_same_command_continues_the_study(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    process = _start("prr-tune", [*TUNE, "--trials", "200", "--storage", storage], tmp_path)

    def two_done() -> bool:
        # Read the file only, never through Optuna: opening the storage while prr-tune creates
        # it would create its tables too, and one of the two creations then fails.
        database = tmp_path / "tune.db"
        if not database.exists():
            return False
        try:
            with closing(sqlite3.connect(f"file:{database}?mode=ro", uri=True)) as connection:
                query = "SELECT count(*) FROM trials WHERE state = 'COMPLETE'"
                return connection.execute(query).fetchone()[0] >= 2
        except sqlite3.Error:  # its tables are still being created
            return False

    _wait_for(two_done, process)
    os.killpg(process.pid, signal.SIGINT)
    sent = time.monotonic()
    out, err = process.communicate(timeout=60)
    assert time.monotonic() - sent < 5.0
    assert process.returncode == 130, (out, err)
    assert "Traceback" not in err
    assert (
        f"prr-tune: interrupted; the finished trials are kept in {storage}: the same command "
        "continues the same study"
    ) in err
    [(name, before)] = _trials(storage).items()
    again = subprocess.run(
        [str(BIN / "prr-tune"), *TUNE, "--trials", "1", "--storage", storage],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert again.returncode == 0, again.stderr
    [(same, after)] = _trials(storage).items()
    assert same == name and len(after) == len(before) + 1
    assert [t.params for t in _complete(after)][: len(_complete(before))] == [
        t.params for t in _complete(before)
    ]
    assert len(_complete(after)) == len(_complete(before)) + 1


@pytest.mark.slow
def test_two_prr_tune_processes_on_one_sqlite_study_lose_and_repeat_no_trial(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    command = [*TUNE, "--trials", "4", "--storage", storage]
    processes = [_start("prr-tune", command, tmp_path) for _ in range(2)]
    for process in processes:
        out, err = process.communicate(timeout=1800)
        assert process.returncode == 0, (out, err)
    [(name, trials)] = _trials(storage).items()
    assert len(trials) == 8 and len(_complete(trials)) == 8, [t.state for t in trials]
    gains = [tuple(sorted(t.params.items())) for t in trials]
    assert len(set(gains)) == 8, gains  # the default gains once, every other point once
    assert sorted(t.number for t in trials) == list(range(8))


def _with_a_file_size_limit(args: list[str], cwd: Path) -> subprocess.CompletedProcess:
    """``prr-run args`` whose files may not grow beyond 64 KiB (``ulimit -f 64``)."""
    limit = 64 * 1024
    return subprocess.run(
        [str(BIN / "prr-run"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=900,
        preexec_fn=lambda: resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit)),
    )


def test_a_file_size_limit_mid_run_names_the_file_and_marks_nothing_finished(tmp_path):
    # 64 KiB: Hydra's .hydra files fit, the run's time series (about 400 KiB) does not, as
    # when a disk fills up during the run (Python ignores SIGXFSZ: the write raises EFBIG).
    process = _with_a_file_size_limit(["output.figures=false", "hydra.run.dir=run"], tmp_path)
    assert process.returncode == 1, (process.stdout, process.stderr)
    assert process.stderr.strip().splitlines()[-1] == (
        f"prr-run: error: cannot write {tmp_path}/run/timeseries.parquet: File too large"
    )
    assert "Traceback" not in process.stderr
    assert not (tmp_path / "run" / METRICS).exists() and not list(tmp_path.rglob("*.tmp"))


def test_a_file_size_limit_in_a_sweep_leaves_its_jobs_unfinished_and_resume_runs_them(tmp_path):
    args = ["--multirun", "controller=as,pd", "hydra.sweep.dir=sweep", "report.out_root=rep"]
    process = _with_a_file_size_limit(args, tmp_path)
    assert process.returncode == 1, (process.stdout, process.stderr)
    assert "Traceback" not in process.stderr
    for job in ("0", "1"):
        assert (
            f"prr-run: job {job}: cannot write {tmp_path}/sweep/{job}/timeseries.parquet: File "
            "too large; "
            "not finished"
        ) in process.stderr
    assert "2 of the sweep's jobs did not finish" in process.stderr
    assert not list((tmp_path / "sweep").glob(f"*/{METRICS}"))
    resumed = run_cli([*args, "resume=true"], tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert sorted(_finished(tmp_path / "sweep")) == ["0", "1"]


@pytest.mark.parametrize("multirun", [False, True], ids=["run", "sweep"])
def test_an_output_folder_that_cannot_be_made_names_the_path(cli, multirun):
    # A file where the folder would go: the same for root, who may write anywhere else.
    (cli.cwd / "taken").write_text("a file, not a folder\n")
    where = "hydra.sweep.dir=taken/sweep" if multirun else "hydra.run.dir=taken/run"
    process = cli(*(["--multirun", "controller=as,pd"] if multirun else []), where)
    assert process.returncode == 1, (process.stdout, process.stderr)
    path = "taken/sweep" if multirun else "taken/run"
    assert process.stderr.strip().splitlines()[-1] == (
        f"prr-run: error: cannot write {path}: Not a directory"
    )
    assert "Traceback" not in process.stderr


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_a_read_only_output_folder_names_the_path(cli):
    folder = cli.cwd / "read-only"
    folder.mkdir()
    folder.chmod(0o500)
    try:
        process = cli("hydra.run.dir=read-only/run")
    finally:
        folder.chmod(0o700)
    assert process.returncode == 1
    assert process.stderr.strip().splitlines()[-1] == (
        "prr-run: error: cannot write read-only/run: Permission denied"
    )


STUDY = Path(__file__).parents[1] / "data" / "robustness-sweep"


@pytest.mark.slow
def test_two_reports_of_one_name_written_at_once_are_each_whole(tmp_path):
    sweeps = []
    for label in ("first", "second"):
        shutil.copytree(STUDY, tmp_path / label)
        sweeps.append(tmp_path / label)
    # The same runs in two places: each page names its sweep's job directories.
    command = ["--name", "same", "--out-root", str(tmp_path / "reports")]
    processes = [_start("prr-report", [str(sweep), *command], tmp_path) for sweep in sweeps]
    for process in processes:
        out, err = process.communicate(timeout=900)
        assert process.returncode == 0, (out, err)
    folder = tmp_path / "reports" / "same"
    markdown = (folder / "report.md").read_text()
    html = (folder / "report.html").read_text()
    # Every page of the report is one writer's (the last one's), not a mix of the two.
    writers = [sweep for sweep in sweeps if str(sweep) in markdown]
    assert len(writers) == 1, writers
    other = sweeps[1 - sweeps.index(writers[0])]
    assert str(other) not in markdown and str(other) not in html
    assert str(writers[0]) in html
    assert not list(folder.glob(".*.tmp")) and (tmp_path / "reports" / ".same.lock").exists()


@pytest.mark.slow
def test_a_small_study_sweep_prints_no_warning(tmp_path):
    """Issue 26: pandas' PerformanceWarning (a fragmented frame, 24 times for 6 jobs) and
    every other warning a user cannot act on stay off the console."""
    process = run_cli(
        ["--multirun", "experiment=robustness", "condition=circle_step_leg2"]
        + ["arm=as_paper,adaptive_paper", "sim.replicates=2", "hydra.sweep.dir=sweep"]
        + ["report.out_root=reports"],
        tmp_path,
        timeout=1200,
    )
    assert process.returncode == 0, process.stderr
    assert "Warning" not in process.stderr and "warn" not in process.stderr.lower()
    assert (tmp_path / "reports" / "robustness" / "report.md").exists()


def test_ctrl_c_inside_a_compiled_call_interrupts_the_job_instead_of_failing_it(
    tmp_path, monkeypatch
):
    """numba turns a KeyboardInterrupt raised during a compiled call into a SystemError caused
    by it; the job is then interrupted (no metrics.json, so resume reruns it), not "failed"."""
    from prr_experiments.cli import run as cli_run
    from prr_experiments.experiment import load_config

    def interrupted(cfg):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as cause:
            raise SystemError("CPUDispatcher returned a result with an exception set") from cause

    monkeypatch.setattr(cli_run, "run_experiment", interrupted)
    with pytest.raises(KeyboardInterrupt):
        cli_run._run_and_write(load_config([]), tmp_path, multirun=True)
    assert not (tmp_path / "metrics.json").exists()
