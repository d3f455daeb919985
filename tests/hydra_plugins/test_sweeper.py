"""prr-run's sweeper end to end: every sweep syntax, the same jobs, files and numbers as
Hydra's basic sweeper, one composition per distinct group combination and none by Hydra, the
whole sweep checked first, and a job's composition error as its ``invalid_config`` under the
basic, joblib and SLURM launchers."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest
import yaml
from hydra.core.singleton import Singleton
from hydra.core.utils import JobStatus
from hydra.types import HydraContext
from omegaconf import OmegaConf

from hydra_plugins.prr_sweeper._composition import PrecomposedConfigLoader
from tests.cli.conftest import run_cli
from tests.hydra_plugins.conftest import master_config

SHORT = ["sim.duration=0.005", "output.timeseries=false", "report.enabled=false"]
JOBLIB = ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]


def _jobs(sweep_dir: Path) -> dict[str, dict]:
    """Each job directory's files: metrics, config and overrides as written."""
    out = {}
    for run_dir in sorted(p for p in sweep_dir.iterdir() if (p / "metrics.json").exists()):
        out[run_dir.name] = {
            "metrics": (run_dir / "metrics.json").read_text(),
            "config": (run_dir / ".hydra" / "config.yaml").read_text(),
            "overrides": (run_dir / ".hydra" / "overrides.yaml").read_text(),
        }
    return out


@pytest.mark.slow
@pytest.mark.parametrize("launcher", [[], JOBLIB], ids=["basic", "joblib"])
def test_every_sweep_syntax_gives_hydras_jobs_files_and_numbers(tmp_path, launcher):
    grid = [
        "experiment=paper_rates",  # hydra.sweeper.params: 5 control rates
        "controller=glob(adaptive*)",
        # One value each (the syntax is what is tested; every job costs Hydra's basic sweeper
        # two compositions, about half a second).
        "payload.mass=range(1,2)",
        "trajectory.speed=choice(0.5)",
    ]
    sweeps = {}
    for sweeper in ("basic", "prr"):
        sweep_dir = tmp_path / sweeper
        process = run_cli(
            ["--multirun", *grid, *SHORT, *launcher, f"hydra/sweeper={sweeper}"]
            + [f"hydra.sweep.dir={sweep_dir}"],
            cwd=tmp_path,
        )
        assert process.returncode == 0, process.stderr
        sweeps[sweeper] = _jobs(sweep_dir)
    assert len(sweeps["prr"]) == 5 * 2
    # Bit for bit: the same config, overrides and metrics (every number) in every job.
    assert sweeps["prr"] == sweeps["basic"]


COUNTING = """
import atexit, sys
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra_plugins.prr_sweeper._groups import GroupComposer
counts = {"groups": [], "hydra": 0}
compose, load_sweep_config = GroupComposer.compose, ConfigLoaderImpl.load_sweep_config
def counted_groups(self, key):
    counts["groups"].append(key)
    return compose(self, key)
def counted_hydra(self, *args):
    counts["hydra"] += 1
    return load_sweep_config(self, *args)
GroupComposer.compose = counted_groups
ConfigLoaderImpl.load_sweep_config = counted_hydra
atexit.register(lambda: print("COUNTS", len(counts["groups"]), counts["hydra"]))
from prr_experiments.cli.run import main
sys.argv = ["prr-run", *sys.argv[1:]]
main()
"""


def test_one_composition_per_distinct_group_combination_and_none_by_hydra(tmp_path):
    script = tmp_path / "counting.py"
    script.write_text(COUNTING)
    process = run_cli(
        [
            str(script),
            "--multirun",
            "experiment=robustness",
            "condition=circle_nominal,circle_lag",
            "arm=as_paper,pd_default",
            "sim.replicates=1",
            "sim.torque_limit=5,6,7",  # values: no composition of their own
            *SHORT,
            f"hydra.sweep.dir={tmp_path}/sweep",
        ],
        cwd=tmp_path,
        executable=sys.executable,
    )
    assert process.returncode == 0, process.stderr
    assert "COUNTS 4 0" in process.stdout  # 2 conditions x 2 arms; 12 jobs
    statuses = [json.loads(p.read_text())["status"] for p in tmp_path.glob("sweep/*/metrics.json")]
    assert statuses == ["completed"] * 12


@pytest.mark.parametrize("launcher", [[], JOBLIB], ids=["basic", "joblib"])
def test_a_job_that_cannot_be_composed_is_its_invalid_config(tmp_path, launcher):
    process = run_cli(
        ["--multirun", "controller=as,nonexistent", "payload.mass=abc,1", *SHORT, *launcher]
        + [f"hydra.sweep.dir={tmp_path}/sweep"],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    # The group combination that cannot be composed is found before the first job...
    assert (
        "prr-run: 2 jobs of 4 cannot be composed (invalid_config): controller=nonexistent is "
        "not an option of the controller group; allowed: adaptive, adaptive_matched, as, "
        "as_diagonal, contouring, contouring_diagonal, cross_coupled, cross_coupled_diagonal, pd"
    ) in process.stderr
    # ... a value that does not fit when its job composes; each is its job's result.
    metrics = [json.loads((tmp_path / "sweep" / j / "metrics.json").read_text()) for j in "0123"]
    assert [m["status"] for m in metrics] == [
        "invalid_config",
        "completed",
        "invalid_config",
        "invalid_config",
    ]
    assert metrics[0]["reason"].startswith("payload.mass = 'abc' is not allowed: a number")
    assert metrics[2]["reason"].startswith("controller=nonexistent is not an option")
    overrides = yaml.safe_load((tmp_path / "sweep" / "2" / ".hydra" / "overrides.yaml").read_text())
    assert overrides[:2] == ["controller=nonexistent", "payload.mass=abc"]
    assert "progress 4/4 runs done, 3 failed" in process.stdout


def test_the_whole_sweep_is_checked_before_its_first_job(tmp_path):
    """A key the schema lacks, in a sweep's hydra.sweeper.params (a user's preset), refuses
    the sweep before any job runs."""
    (tmp_path / "conf" / "grid").mkdir(parents=True)
    (tmp_path / "conf" / "grid" / "bad.yaml").write_text(
        "# @package _global_\nhydra:\n  sweeper:\n    params:\n      sim.sensor.sed: 1,2\n"
    )
    process = run_cli(
        ["--config-dir", str(tmp_path / "conf"), "--multirun", "+grid=bad", *SHORT]
        + ["hydra.sweep.dir=sweep"],
        cwd=tmp_path,
    )
    assert process.returncode == 2, (process.stdout, process.stderr)
    assert "sim.sensor.sed is not a key" in process.stderr
    assert "Did you mean sim.sensor.seed?" in process.stderr
    assert not list((tmp_path / "sweep").glob("*/metrics.json"))


@pytest.mark.parametrize("launcher", [[], JOBLIB], ids=["basic", "joblib"])
def test_a_combination_of_options_that_each_compose_fails_as_its_jobs_invalid_config(
    tmp_path, launcher
):
    """Before its first job a sweep composes a few combinations that together name every
    option (here payload=none with controller=as, payload=mirrored with controller=pd); the
    one combination that cannot be composed (mirrored with as: no mirror/as) is found when its
    job comes, by the process that runs it, and is that job's invalid_config."""
    (tmp_path / "conf" / "mirror").mkdir(parents=True)
    (tmp_path / "conf" / "mirror" / "pd.yaml").write_text("# @package hydra.job.env_set\nM: pd\n")
    (tmp_path / "conf" / "payload").mkdir()
    (tmp_path / "conf" / "payload" / "mirrored.yaml").write_text(
        "defaults:\n  - /schema/payload/payload@_here_\n  - /mirror: ${controller}\n"
        "  - _self_\nname: mirrored\nmass: 0.5\n"
    )
    process = run_cli(
        ["--config-dir", str(tmp_path / "conf"), "--multirun", "payload=none,mirrored"]
        + ["controller=as,pd", *SHORT, *launcher, f"hydra.sweep.dir={tmp_path}/sweep"],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    assert "cannot be composed" not in process.stderr
    metrics = [json.loads((tmp_path / "sweep" / j / "metrics.json").read_text()) for j in "0123"]
    statuses = [m["status"] for m in metrics]
    assert statuses == ["completed", "completed", "invalid_config", "completed"]
    assert metrics[2]["reason"] == "mirror=as is not an option of the mirror group; allowed: pd"
    assert "progress 4/4 runs done, 1 failed" in process.stdout


def test_the_sweeps_check_on_the_joblib_workers_gives_hydras_jobs_files_and_numbers(tmp_path):
    """Two of the three group combinations this sweep checks are composed on the joblib
    workers, and the job of each is the basic sweeper's, file for file and number for number;
    one that cannot be composed there is found before the first job, with Hydra's error."""
    grid = ["controller=as,pd,adaptive", "payload=none,one_kg", *SHORT, *JOBLIB]
    sweeps = {}
    for sweeper in ("basic", "prr"):
        sweep_dir = tmp_path / sweeper
        process = run_cli(
            ["--multirun", *grid, f"hydra/sweeper={sweeper}", f"hydra.sweep.dir={sweep_dir}"],
            cwd=tmp_path,
        )
        assert process.returncode == 0, process.stderr
        sweeps[sweeper] = _jobs(sweep_dir)
    assert len(sweeps["prr"]) == 6 and sweeps["prr"] == sweeps["basic"]
    process = run_cli(
        ["--multirun", "controller=as,pd,nonexistent", *SHORT, *JOBLIB]
        + [f"hydra.sweep.dir={tmp_path}/failing"],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    assert "prr-run: 1 job of 3 cannot be composed (invalid_config): controller=nonexistent" in (
        process.stderr
    )
    metrics = [json.loads((tmp_path / "failing" / j / "metrics.json").read_text()) for j in "012"]
    assert [m["status"] for m in metrics] == ["completed", "completed", "invalid_config"]


def _slurm_launcher(hydra_loader, master):
    from hydra_plugins.prr_slurm_launcher.prr_slurm_launcher import PrrSlurmLauncher

    settings = OmegaConf.to_container(master.hydra.launcher, resolve=True)
    settings.pop("_target_")
    launcher = PrrSlurmLauncher(**settings)
    context = HydraContext(config_loader=PrecomposedConfigLoader(hydra_loader), callbacks=None)
    return launcher, context


def test_the_slurm_launchers_task_runs_the_job_runner(hydra_loader, tmp_path, monkeypatch):
    pytest.importorskip("submitit")
    import cloudpickle
    import submitit

    from tests.hydra_plugins.test_job import RecordingCallbacks, recording_task

    subdir = "hydra.sweep.subdir=job${hydra.job.num}"
    master = master_config(
        hydra_loader, ["hydra/launcher=slurm", f"hydra.sweep.dir={tmp_path}", subdir]
    )
    launcher, context = _slurm_launcher(hydra_loader, master)
    context.callbacks = RecordingCallbacks()
    context.config_loader.load_sweep_config(master, ["payload.mass=1"])  # a composition
    seen = []
    launcher.setup(hydra_context=context, task_function=recording_task(seen), config=master)
    # What each array task unpickles: the launcher without the sweep's compositions.
    task = cloudpickle.loads(cloudpickle.dumps(launcher))
    assert task.hydra_context.config_loader._cache.compositions == {}
    assert launcher.hydra_context.config_loader._cache.compositions != {}

    class Environment:
        job_id = "77_1"

    monkeypatch.setattr(submitit, "JobEnvironment", Environment)
    state = Singleton.get_state()
    good = task(["payload.mass=1"], "hydra.sweep.dir", 1, "job_id_for_1", state)
    assert good.status == JobStatus.COMPLETED and good.return_value == 42.0
    assert "    id: '77_1'\n" in (tmp_path / "job1" / ".hydra" / "hydra.yaml").read_text()
    bad = task(["payload.mass=heavy"], "hydra.sweep.dir", 2, "job_id_for_2", state)
    assert bad.return_value == float("inf")
    metrics = json.loads((tmp_path / "job2" / "metrics.json").read_text())
    assert metrics["status"] == "invalid_config"
    assert metrics["reason"].startswith("payload.mass = 'heavy' is not allowed: a number")
    # Where the submitting side looks for the job's result: the same directory.
    assert launcher._run_dir(tmp_path, 2, ["payload.mass=heavy"]) == tmp_path / "job2"
    assert launcher._run_dir(tmp_path, 1, ["payload.mass=1"]) == tmp_path / "job1"
