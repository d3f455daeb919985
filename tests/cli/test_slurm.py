"""Sweeps and tuning on a real one-node SLURM cluster (``scripts/slurm-local.sh``).

Skipped with the reason where the cluster cannot be started (SLURM not installed, not root);
with ``CI=true`` they must run (``.ci/run`` installs the packages). One xdist group, so a
single test process starts the cluster and stops it at the end (if it started it).
"""

import json
import os
import shutil
import subprocess
import time
from pathlib import Path

import optuna
import pytest

from tests.cli.conftest import BIN, run_cli

pytestmark = [pytest.mark.slurm, pytest.mark.xdist_group("slurm")]

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "slurm-local.sh"
# Fast polling and no long wait for result files: a local filesystem shows them at once.
FAST = ["hydra/launcher=slurm", "hydra.launcher.poll_s=1", "hydra.launcher.result_wait_s=2"]
SHORT = ["sim.duration=0.01", "output.timeseries=false"]


def _unavailable() -> str | None:
    missing = [name for name in ("slurmctld", "slurmd", "sbatch", "munged") if not _found(name)]
    if missing:
        return (
            f"SLURM is not installed ({', '.join(missing)} missing): apt-get install slurmctld "
            "slurmd slurm-client munge, or run scripts/slurm-local.sh start as root"
        )
    if os.geteuid() != 0:
        return "starting the one-node SLURM cluster needs root (scripts/slurm-local.sh)"
    return None


def _found(name: str) -> bool:
    return shutil.which(name) is not None or Path("/usr/sbin", name).exists()


def _skip_or_fail(reason: str) -> None:
    if os.environ.get("CI") == "true":
        pytest.fail(f"CI=true requires the SLURM tests to run, but {reason}")
    pytest.skip(reason)


def _script(command: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [str(SCRIPT), command], capture_output=True, text=True, timeout=600, check=False
    )


@pytest.fixture(scope="session")
def slurm_cluster():
    """A running one-node cluster; stopped at the end of the session if it started it."""
    reason = _unavailable()
    if reason:
        _skip_or_fail(reason)
    was_running = _script("status").returncode == 0
    started = _script("start")
    try:
        if started.returncode != 0:
            _skip_or_fail(f"scripts/slurm-local.sh start failed: {started.stderr.strip()}")
        yield
    finally:
        if not was_running:
            stopped = _script("stop")
            assert stopped.returncode == 0, stopped.stderr


def _states(job_ids: list[str], settle_s: float = 30.0) -> dict[str, str]:
    """SLURM's own view of the jobs (finished ones stay listed for MinJobAge = 300 s), once
    none is still winding down: a job's result file is written before SLURM calls it ended."""
    deadline = time.monotonic() + settle_s
    while True:
        output = subprocess.run(
            ["squeue", "--noheader", "--array", "--states=all", "--format=%i|%T", "--jobs"]
            + [",".join(sorted({j.split("_")[0] for j in job_ids}))],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        states = dict(line.split("|") for line in output.split())
        if not set(states.values()) & {"RUNNING", "COMPLETING"} or time.monotonic() > deadline:
            return states
        time.sleep(0.5)


def _submitted(stdout: str) -> tuple[str, str | None]:
    """The array id and the warm-up job id from the ``submitted ...`` line."""
    line = next(line for line in stdout.splitlines() if "as SLURM array" in line)
    words = line.split()
    array = words[words.index("array") + 1]
    warm = words[words.index("job") + 1] if "warm-up job" in line else None
    return array, warm


def _metrics(run_dir: Path) -> dict:
    return json.loads((run_dir / "metrics.json").read_text())


def test_study_runs_as_a_slurm_array_with_progress_failures_and_report(slurm_cluster, tmp_path):
    # The one-command study path, experiment=sync_benefit narrowed to 3 runs; array task 2
    # fails in its sbatch setup line (as a failing `module load` would), before its run.
    fail_task_2 = 'hydra.launcher.setup=["[ \\"$SLURM_ARRAY_TASK_ID\\" != 2 ] || exit 3"]'
    process = run_cli(
        [
            "--multirun",
            "experiment=sync_benefit",
            *FAST,
            fail_task_2,
            "controller=as,adaptive,pd",
            "payload=none",
            "sim.control_rate=10000",
            "trajectory.speed=1",
            "estimator=composite",
            *SHORT,
            f"hydra.sweep.dir={tmp_path}/sweep",
            f"report.out_root={tmp_path}/reports",
            "report.name=slurm",
        ],
        cwd=tmp_path,
        timeout=300,
    )
    assert process.returncode == 0, process.stderr
    array, warm = _submitted(process.stdout)
    # SLURM ran them: the warm-up job, then the three array tasks, one failed.
    tasks = [f"{array}_{i}" for i in range(3)]
    assert warm is not None
    states = _states([warm, *tasks])
    assert [states[j] for j in (warm, *tasks)] == ["COMPLETED", "COMPLETED", "COMPLETED", "FAILED"]
    submitit = tmp_path / "sweep" / ".submitit"
    assert {p.name for p in submitit.iterdir()} >= {warm, *tasks}
    for task in tasks[:2]:
        assert f"job_id={task}" in (submitit / task / f"{task}_0_log.out").read_text()
    sweep = tmp_path / "sweep"
    assert [_metrics(sweep / str(i))["status"] for i in (0, 1)] == ["completed", "completed"]
    assert [_metrics(sweep / str(i))["controller"] for i in (0, 1)] == ["as", "adaptive"]
    # The failed job: recorded, said on stderr, in the report; the sweep went on.
    assert not (sweep / "2" / "metrics.json").exists()
    failure = json.loads((sweep / "2" / "job_failure.json").read_text())
    assert failure["status"] == "job_failed"
    assert f"SLURM job {array}_2 ended FAILED without writing metrics.json" in failure["reason"]
    assert f"prr-run: job 2: SLURM job {array}_2 ended FAILED" in process.stderr
    # Progress on the submitting console, from nothing to every job.
    progress = [line for line in process.stdout.splitlines() if "progress" in line]
    assert progress[0].startswith("prr-run: progress 0/3 runs done, 0 failed; SLURM: ")
    assert progress[-1] == "prr-run: progress 3/3 runs done, 1 failed; SLURM: 0 running, 0 pending"
    report = (tmp_path / "reports" / "slurm" / "report.md").read_text()
    assert "3 runs, 2 completed, 1 job_failed." in report
    assert "(launcher `slurm`)" in report
    made_by = next(line for line in report.splitlines() if line.startswith("Made by"))
    assert "prr-run --multirun hydra/launcher=slurm hydra.launcher.poll_s=1" in made_by
    assert "experiment=sync_benefit controller=as,adaptive,pd" in made_by
    assert "| job_failed |" in report.split("## Failed and unfinished runs", 1)[1]


def _one_at_a_time(tmp_path: Path, report: str) -> list[str]:
    """A two-job sweep (A-S, PD) that SLURM runs one task at a time, without a warm-up job."""
    return [
        "--multirun",
        *FAST,
        "hydra.launcher.array_parallelism=1",
        "hydra.launcher.warm_cache=false",
        "controller=as,pd",
        *SHORT,
        f"hydra.sweep.dir={tmp_path}/sweep",
        f"report.out_root={tmp_path}/reports",
        f"report.name={report}",
    ]


def test_resume_after_scancel_submits_only_the_cancelled_job(slurm_cluster, tmp_path):
    # One job at a time, no warm-up job: task 1 waits while task 0 runs, and is cancelled.
    overrides = _one_at_a_time(tmp_path, "cut")
    stderr = (tmp_path / "stderr.txt").open("w")
    sweep_run = subprocess.Popen(
        [str(BIN / "prr-run"), *overrides],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=stderr,
        text=True,
    )
    lines = []
    for line in sweep_run.stdout:
        lines.append(line)
        if "as SLURM array" in line:
            array, _ = _submitted(line)
            assert _states([f"{array}_1"], settle_s=0)[f"{array}_1"] == "PENDING"
            subprocess.run(["scancel", f"{array}_1"], check=True)
    lines += sweep_run.stdout.readlines()
    assert sweep_run.wait(timeout=300) == 0
    stderr.close()
    sweep = tmp_path / "sweep"
    states = _states([f"{array}_0", f"{array}_1"])
    # A pending array task that is cancelled leaves squeue at once (no accounting to ask).
    assert states[f"{array}_0"] == "COMPLETED" and f"{array}_1" not in states
    assert (
        f"job 1: SLURM job {array}_1 left SLURM's queue without writing metrics.json"
        in (tmp_path / "stderr.txt").read_text()
    )
    assert "1 job_failed" in (tmp_path / "reports" / "cut" / "report.md").read_text()
    first = (sweep / "0" / "metrics.json").stat().st_mtime_ns
    resumed = run_cli([*overrides, "resume=true"], cwd=tmp_path, timeout=300)
    assert resumed.returncode == 0, resumed.stderr
    assert "prr-run: job 0: finished before (completed), skipped" in resumed.stdout
    again, _ = _submitted(resumed.stdout)
    assert "submitted 1 job as SLURM array" in resumed.stdout
    assert _states([again]) == {again: "COMPLETED"}  # one job (submitit: no array for one)
    assert (sweep / "0" / "metrics.json").stat().st_mtime_ns == first
    assert _metrics(sweep / "1")["status"] == "completed"
    assert _metrics(sweep / "1")["controller"] == "pd"
    assert not (sweep / "1" / "job_failure.json").exists()
    assert "2 runs, 2 completed." in (tmp_path / "reports" / "cut" / "report.md").read_text()


def test_a_controller_restarted_mid_sweep_leaves_the_sweep_recoverable(slurm_cluster, tmp_path):
    """Issue 26, item 7: ``slurm-local.sh stop`` then ``start`` (munged, slurmctld, slurmd)
    as the array is submitted. The submitting side keeps asking squeue (an unanswered poll is
    tried again). A task whose launch the restart dropped (slurmctld sent it to a slurmd that
    was stopping: SLURM shows it RUNNING until the node next registers, holding the array's one
    slot) is cancelled after ``start_wait_s`` without a log and recorded ``job_failed``; a task
    that launched runs on. Either way the sweep ends, and ``resume=true`` completes it without
    running a finished job again."""
    overrides = [*_one_at_a_time(tmp_path, "restarted"), "hydra.launcher.start_wait_s=20"]
    sweep_run = subprocess.Popen(
        [str(BIN / "prr-run"), *overrides],
        cwd=tmp_path,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    for line in sweep_run.stdout:
        if "as SLURM array" in line:
            assert _script("stop").returncode == 0
            restarted = _script("start")
            assert restarted.returncode == 0, restarted.stderr
            break
    _, err = sweep_run.communicate(timeout=600)
    assert sweep_run.returncode == 0, err
    assert "Traceback" not in err
    sweep = tmp_path / "sweep"
    for job in ("0", "1"):
        failure = sweep / job / "job_failure.json"
        if failure.exists():  # the dropped launch: why, and how to go on
            reason = json.loads(failure.read_text())["reason"]
            assert "never started" in reason and "resume=true" in reason, reason
        else:
            assert _metrics(sweep / job)["status"] == "completed"
    before = {path.parent.name: path.stat().st_mtime_ns for path in sweep.glob("*/metrics.json")}
    resumed = run_cli([*overrides, "resume=true"], cwd=tmp_path, timeout=600)
    assert resumed.returncode == 0, resumed.stderr
    assert {_metrics(sweep / job)["status"] for job in ("0", "1")} == {"completed"}
    for job, stamp in before.items():
        assert (sweep / job / "metrics.json").stat().st_mtime_ns == stamp
    assert "2 runs, 2 completed." in (tmp_path / "reports" / "restarted" / "report.md").read_text()


def test_tune_workers_share_one_sqlite_study(slurm_cluster, tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    process = subprocess.run(
        [
            str(BIN / "prr-tune"),
            "--controller=pd",
            "--trials=5",
            "--slurm-workers=2",
            "--slurm-poll-s=1",
            f"--storage={storage}",
            "--study=pd-slurm",
            "--torque-limit=25",
            "sim.duration=0.01",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert process.returncode == 0, process.stderr
    assert "prr-tune: 2 SLURM workers" in process.stdout and "[3, 2] trials" in process.stdout
    workers = sorted(
        p.name for p in (tmp_path / "prr-tune-slurm").iterdir() if p.is_dir() and "_" in p.name
    )
    assert len(workers) == 2
    assert set(_states(workers).values()) == {"COMPLETED"}
    study = optuna.load_study(study_name="pd-slurm", storage=storage)
    assert len(study.trials) == 5
    assert all(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials)
    assert study.trials[0].params == {"K_p": 2.0e5, "K_d": 2.0e3}  # queued once, run once
    gains = {tuple(sorted(t.params.items())) for t in study.trials}
    assert len(gains) == 5  # the workers' own seeds: no trial proposed twice
    assert "prr-tune: study 'pd-slurm', 5 trials" in process.stdout


def test_without_slurm_it_skips_with_the_reason_unless_ci_requires_it(monkeypatch):
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.setattr(Path, "exists", lambda self: False)
    reason = _unavailable()
    assert reason.startswith("SLURM is not installed (slurmctld, slurmd, sbatch, munged missing)")
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="SLURM is not installed"):
        _skip_or_fail(reason)
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true requires the SLURM tests to run"):
        _skip_or_fail(reason)
