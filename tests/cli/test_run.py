import gc
import json
import signal
import subprocess

import numpy as np
import pandas as pd
import pytest

from prr_experiments.cli import run
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.published import TABLE_2
from prr_experiments.sim.interrupts import compiled_calls, interruptible
from tests.cli.conftest import BIN


def _only_run_dir(root):
    runs = [path.parent for path in root.rglob("metrics.json")]
    assert len(runs) == 1, runs
    return runs[0]


def test_default_run_writes_every_output_and_prints_table_2(cli):
    process = cli()
    assert process.returncode == 0, process.stderr
    run_dir = _only_run_dir(cli.cwd / "outputs" / "runs")
    assert run_dir.name.endswith("_as")
    for name in (
        "timeseries.parquet",
        "fig2_pose.png",
        "fig3_pose_error.png",
        "fig4_torque.png",
        "parameters.png",
        ".hydra/config.yaml",
    ):
        assert (run_dir / name).is_file(), name
    metrics = json.loads((run_dir / "metrics.json").read_text())
    assert metrics["status"] == "completed" and metrics["controller"] == "as"
    # The console table shows these very numbers beside the paper's.
    row = next(line for line in process.stdout.splitlines() if line.startswith("max x error (mm)"))
    assert row.split()[-2:] == [f"{metrics['x_err_max_mm']:.3f}", f"{TABLE_2['x_err_max_mm']:.3f}"]
    frame = pd.read_parquet(run_dir / "timeseries.parquet")
    assert len(frame) == metrics["samples"] == 301
    error_mm = (frame["x"] - frame["x_d"]).to_numpy() * 1e3
    assert error_mm[np.argmax(np.abs(error_mm))] == pytest.approx(metrics["x_err_max_mm"])
    assert not list(run_dir.glob("*.tmp")) and not list(run_dir.glob(".*.tmp"))
    assert not (run_dir / "mechanism.gif").exists()  # output.animation is off by default


def test_animation_is_written_on_request(cli):
    process = cli("output.animation=true", "output.figures=false", "sim.control_rate=2000")
    assert process.returncode == 0, process.stderr
    run_dir = _only_run_dir(cli.cwd / "outputs" / "runs")
    gif = run_dir / "mechanism.gif"
    assert gif.is_file() and 0 < gif.stat().st_size < 3e6
    assert gif.read_bytes()[:6] == b"GIF89a"
    assert [
        p.name for p in run_dir.iterdir() if p.name.startswith(".") and p.name != ".hydra"
    ] == []


def test_python_api_runs_the_same_experiment(cli):
    process = cli("controller=pd", "output.figures=false")
    assert process.returncode == 0, process.stderr
    metrics = json.loads((_only_run_dir(cli.cwd / "outputs") / "metrics.json").read_text())
    outcome = run_experiment(load_config(["controller=pd"]))
    assert outcome.metrics["x_err_max_mm"] == metrics["x_err_max_mm"]
    assert outcome.result.controller == "pd"


def test_help_lists_groups_and_cfg_job_prints_the_config(cli):
    help_text = cli("--help").stdout
    assert (
        "controller: adaptive, adaptive_matched, as, as_diagonal, contouring, "
        "contouring_diagonal, cross_coupled, cross_coupled_diagonal, pd" in help_text
    )
    assert "estimator: composite, gradient, none, oracle" in help_text
    job = cli("--cfg", "job", "controller=pd")
    assert job.returncode == 0 and "name: pd" in job.stdout and "K_p: 200000.0" in job.stdout
    assert not (cli.cwd / "outputs").exists()


def test_shell_completion_completes_groups_and_keys(cli):
    """The installed bash completion asks ``prr-run -sc query=bash`` for candidates."""
    install = cli("-sc", "install=bash")
    assert install.returncode == 0 and "query=bash" in install.stdout
    bin_dir = str(BIN)
    env = {"PATH": f"{bin_dir}:/usr/bin:/bin", "COMP_LINE": "prr-run controller="}
    groups = subprocess.run(
        [str(BIN / "prr-run"), "-sc", "query=bash"], env=env, capture_output=True, text=True
    )
    assert groups.stdout.split() == [
        "controller=adaptive",
        "controller=adaptive_matched",
        "controller=as",
        "controller=as_diagonal",
        "controller=contouring",
        "controller=contouring_diagonal",
        "controller=cross_coupled",
        "controller=cross_coupled_diagonal",
        "controller=pd",
    ]
    env["COMP_LINE"] = "prr-run controller=pd controller.K"
    keys = subprocess.run(
        [str(BIN / "prr-run"), "-sc", "query=bash"], env=env, capture_output=True, text=True
    )
    assert sorted(keys.stdout.split()) == ["controller.K_d=", "controller.K_p="]


def test_user_config_dir_adds_options(cli, tmp_path):
    user = tmp_path / "my_conf" / "controller"
    user.mkdir(parents=True)
    (user / "soft_pd.yaml").write_text(
        "defaults:\n  - /schema/controller/pd@_here_\n  - _self_\nname: soft_pd\nK_p: 1.0e5\n"
    )
    (user / "no_schema.yaml").write_text("name: pd\nK_p: 1.0e5\n")
    refused = cli("--config-dir", str(tmp_path / "my_conf"), "controller=no_schema")
    assert refused.returncode == 2
    assert "controller.K_p is not a key of ControllerConfig" in refused.stderr
    assert "config file controller/no_schema.yaml" in refused.stderr
    schemas = "as|adaptive|adaptive_matched|pd|as_diagonal|cross_coupled|cross_coupled_diagonal"
    assert f"/schema/controller/<{schemas}|contouring|contouring_diagonal>@_here_" in (
        refused.stderr
    )
    process = cli(
        "--config-dir", str(tmp_path / "my_conf"), "controller=soft_pd", "output.figures=false"
    )
    assert process.returncode == 0, process.stderr
    config = (_only_run_dir(cli.cwd / "outputs") / ".hydra" / "config.yaml").read_text()
    assert "K_p: 100000.0" in config and "K_d: 2000.0" in config  # the schema's default


def test_multirun_keeps_going_past_a_bad_job(cli):
    process = cli(
        "--multirun",
        "controller=pd",
        "controller.K_p=-1,2e5",
        "output.figures=false",
        "hydra.sweep.dir=sweep",
    )
    assert process.returncode == 0, process.stderr
    statuses = sorted(
        json.loads(path.read_text())["status"]
        for path in (cli.cwd / "sweep").glob("*/metrics.json")
    )
    assert statuses == ["completed", "invalid_config"]


def test_mujoco_plant_from_the_cli(cli):
    pytest.importorskip("mujoco")
    process = cli("sim.plant=mujoco", "output.figures=false")
    assert process.returncode == 0, process.stderr
    metrics = json.loads((_only_run_dir(cli.cwd / "outputs") / "metrics.json").read_text())
    assert metrics["status"] == "completed" and metrics["plant"] == "mujoco"
    assert 0 <= metrics["constraint_residual_max_m"] < 1e-6


def test_cli_writes_replicates_and_a_single_run_is_unchanged(cli):
    replicated = cli("sim.replicates=3", "sim.sensor.position_noise=1e-6", "output.figures=false")
    assert replicated.returncode == 0, replicated.stderr
    run_dir = next((cli.cwd / "outputs").rglob("replicates.parquet")).parent
    rows = pd.read_parquet(run_dir / "replicates.parquet")
    metrics = json.loads((run_dir / "metrics.json").read_text())
    assert len(rows) == 3 and metrics["replicates"] == 3
    frame = pd.read_parquet(run_dir / "timeseries.parquet")
    assert "replicate" not in frame and len(frame) == metrics["samples"]
    single = run_experiment(load_config([]))
    assert "replicates" not in single.metrics and not single.replicate_metrics


def test_timeseries_parquet_holds_the_result_table(robot, tmp_path):
    """What a run writes (pyarrow, straight from the arrays) reads back as to_dataframe()."""
    from prr_experiments import trajectories as tr
    from prr_experiments.control import pd_controller
    from prr_experiments.io import write_parquet
    from prr_experiments.sim import SimSettings, simulate

    result = simulate(robot, pd_controller(robot), tr.paper(), SimSettings(duration=0.002))
    write_parquet(tmp_path / "timeseries.parquet", result.to_arrow())
    pd.testing.assert_frame_equal(
        pd.read_parquet(tmp_path / "timeseries.parquet"), result.to_dataframe()
    )


def test_a_sweep_process_freezes_its_long_lived_objects_once(monkeypatch):
    """After a process's first sweep job, the objects alive then (the loaded core) are out of
    every later full collection's way; later jobs do not freeze their own objects."""
    gc.unfreeze()
    monkeypatch.setattr(run, "_frozen_after_first_job", False)  # as in a fresh process
    try:
        run.freeze_after_first_job()
        frozen = gc.get_freeze_count()
        assert frozen > 0
        later = [[index] for index in range(1000)]  # a later job's objects (tracked lists)
        run.freeze_after_first_job()
        # Still in the collector's generations, not frozen (the freeze count itself moves by
        # an object or two as frozen objects die and the interpreter runs).
        collected = {id(obj) for generation in (0, 1, 2) for obj in gc.get_objects(generation)}
        assert all(id(one) in collected for one in later)
    finally:
        gc.unfreeze()


def _failing_run(ctrl_c: bool):
    """A run that fails the way a Ctrl-C landing in a compiled call's return made it fail:
    a SystemError without the KeyboardInterrupt as its cause."""

    def failing(cfg):
        with compiled_calls():
            if ctrl_c:
                signal.raise_signal(signal.SIGINT)  # recorded, not raised, in a compiled call
            raise SystemError("CPUDispatcher(first_bad_pose) returned a result with an error set")

    return failing


def test_a_job_whose_error_follows_a_ctrl_c_is_interrupted_not_failed(monkeypatch, tmp_path):
    monkeypatch.setattr(run, "run_experiment", _failing_run(ctrl_c=True))
    cfg = load_config(["output.figures=false"])
    with interruptible(), pytest.raises(KeyboardInterrupt):
        run._run_and_write(cfg, tmp_path, multirun=True)
    assert not (tmp_path / "metrics.json").exists()  # unfinished: resume=true reruns it


def test_a_job_that_fails_without_a_ctrl_c_is_failed_with_its_reason(monkeypatch, tmp_path):
    monkeypatch.setattr(run, "run_experiment", _failing_run(ctrl_c=False))
    cfg = load_config(["output.figures=false"])
    with interruptible():
        metrics = run._run_and_write(cfg, tmp_path, multirun=True)
    assert metrics["status"] == "failed" and "SystemError" in metrics["reason"]
    assert json.loads((tmp_path / "metrics.json").read_text()) == metrics
