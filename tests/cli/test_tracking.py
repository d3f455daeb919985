"""tracking=mlflow against a real local MLflow file store: a joblib sweep read back through
MLflow's client equals its files (``summary.csv``, each job's ``metrics.json``); the parent
and its children; a tracker that cannot be reached costs one warning line and nothing else;
tracking=none imports no MLflow."""

from __future__ import annotations

import json
import math
import re
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from prr_experiments.cli.tracking import PARENT_FILE, PARENT_TAG, config_params, metrics_and_tags
from prr_experiments.config.build import ConfigError
from prr_experiments.config.groups.tracking import build_tracking
from prr_experiments.experiment import load_config
from tests.cli.conftest import run_cli

mlflow = pytest.importorskip("mlflow")

SHORT = ["sim.duration=0.05", "output.timeseries=false"]
#: What the tracker warns with, once per failure.
WARNING = "prr-run: warning: MLflow tracking to "


def _client(uri: str, monkeypatch):
    monkeypatch.setenv("MLFLOW_ALLOW_FILE_STORE", "true")
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _same_text(tracked: str, written: str) -> bool:
    """A param against its ``summary.csv`` cell: equal numbers (a column with gaps is float
    there), else equal text (``None`` is an empty cell)."""
    if tracked == "None":
        return written == ""
    try:
        return float(tracked) == float(written)
    except ValueError:
        return tracked == written


def _same_number(tracked: float, written) -> bool:
    value = math.nan if written is None else float(written)
    return (math.isnan(tracked) and math.isnan(value)) or tracked == value


@pytest.mark.slow
def test_a_tracked_sweep_reads_back_as_its_files(tmp_path, monkeypatch):
    uri = (tmp_path / "mlruns").as_uri()
    process = run_cli(
        [
            "--multirun",
            "hydra/launcher=joblib",
            "hydra.launcher.n_jobs=2",
            "tracking=mlflow",
            f"tracking.uri={uri}",
            "tracking.experiment=tracked",
            "controller=as,pd",
            "sim.replicates=2",
            "sim.sensor.position_noise=1e-6",
            "output.figures=true",
            *SHORT,
            "hydra.sweep.dir=sweep",
            f"report.out_root={tmp_path}/reports",
            "report.name=tracked",
        ],
        tmp_path,
    )
    assert process.returncode == 0, process.stderr
    assert WARNING not in process.stderr
    client = _client(uri, monkeypatch)
    experiment = client.get_experiment_by_name("tracked")
    runs = client.search_runs([experiment.experiment_id])
    parents = [run for run in runs if PARENT_TAG not in run.data.tags]
    children = [run for run in runs if PARENT_TAG in run.data.tags]
    assert len(parents) == 1 and len(children) == 2
    parent = parents[0]
    recorded = json.loads((tmp_path / "sweep" / PARENT_FILE).read_text())
    assert parent.info.run_id == recorded["run_id"] and parent.info.status == "FINISHED"
    assert {run.data.tags[PARENT_TAG] for run in children} == {parent.info.run_id}
    assert parent.data.metrics == {"runs": 2, "finished": 2, "failed": 0, "unfinished": 0}
    summary_file = tmp_path / "reports" / "tracked" / "summary.csv"
    logged = Path(client.download_artifacts(parent.info.run_id, "summary.csv", str(tmp_path)))
    assert logged.read_bytes() == summary_file.read_bytes()

    summary = pd.read_csv(summary_file, dtype=str, keep_default_na=False).set_index("run_dir")
    for child in children:
        run_dir = Path(child.data.tags["run_dir"])
        row = summary.loc[str(Path("sweep") / run_dir.name)]
        metrics = json.loads((run_dir / "metrics.json").read_text())
        assert metrics["status"] == "completed" and child.info.status == "FINISHED"
        # Params: exactly the flattened config summary.csv holds for this job.
        written = {key[4:]: row[key] for key in row.index if key.startswith("cfg.") and row[key]}
        tracked = {key: value for key, value in child.data.params.items() if value != "None"}
        assert set(tracked) == set(written)
        assert all(_same_text(tracked[key], written[key]) for key in written), row.name
        # Metrics: every number of metrics.json (the replicates' means and intervals too),
        # and the same in summary.csv; its texts and flags as tags.
        numbers = {key: value for key, value in metrics.items() if key in child.data.metrics}
        assert set(child.data.metrics) == {
            key for key, value in metrics.items() if not isinstance(value, str | bool)
        }
        assert "position_err_rms_mm_ci_low" in numbers and metrics["replicates"] == 2
        for key, value in numbers.items():
            assert _same_number(child.data.metrics[key], value), key
            if key in row.index and row[key] != "":
                assert _same_number(child.data.metrics[key], row[key]), key
        for key in ("status", "reason", "controller", "estimator", "oracle"):
            assert child.data.tags[key] == str(metrics[key])
        artifacts = {item.path for item in client.list_artifacts(child.info.run_id)}
        assert {"metrics.json", "fig2_pose.png", "fig4_torque.png", "hydra"} <= artifacts
        copy = client.download_artifacts(child.info.run_id, "metrics.json", str(tmp_path))
        assert Path(copy).read_bytes() == (run_dir / "metrics.json").read_bytes()


@pytest.mark.slow
def test_an_unreachable_tracker_costs_a_sweep_one_warning_line(tmp_path):
    # Port 9 (discard) refuses connections: the server is down.
    uri = "http://127.0.0.1:9"
    process = run_cli(
        ["--multirun", "tracking=mlflow", f"tracking.uri={uri}", "controller=as,pd", *SHORT]
        + ["hydra.sweep.dir=sweep", "report.enabled=false", "output.figures=false"],
        tmp_path,
    )
    assert process.returncode == 0, process.stderr
    warnings = [line for line in process.stderr.splitlines() if line.startswith(WARNING)]
    assert len(warnings) == 1, process.stderr
    assert warnings[0].startswith(f"{WARNING}{uri} failed (")
    assert warnings[0].endswith("; the run goes on and writes its files as usual")
    assert "Retrying" not in process.stdout + process.stderr  # urllib3's own, once per retry
    # The jobs know the parent failed, so they did not each wait for the server.
    assert "failed" in json.loads((tmp_path / "sweep" / PARENT_FILE).read_text())
    for job in ("0", "1"):
        metrics = json.loads((tmp_path / "sweep" / job / "metrics.json").read_text())
        assert metrics["status"] == "completed"


def test_a_bad_tracking_uri_is_a_warning_and_the_single_run_writes_its_files(tmp_path):
    process = run_cli(["tracking=mlflow", "tracking.uri=nosuchscheme://x", *SHORT], tmp_path)
    assert process.returncode == 0, process.stderr
    warnings = [line for line in process.stderr.splitlines() if line.startswith(WARNING)]
    assert len(warnings) == 1, process.stderr
    assert re.match(rf"{re.escape(WARNING)}nosuchscheme://x failed \(\w+: .+\); ", warnings[0])
    (metrics_file,) = (tmp_path / "outputs" / "runs").glob("*/metrics.json")
    assert json.loads(metrics_file.read_text())["status"] == "completed"
    assert (metrics_file.parent / "fig2_pose.png").is_file()


IMPORTS = """
import sys
from pathlib import Path
from prr_experiments.cli.run import run_job
from prr_experiments.experiment import load_config
cfg = load_config(sys.argv[1:])
run_job(cfg, Path("run"), multirun=False)
print(sorted(name for name in sys.modules if name.split(".")[0] == "mlflow")[:1])
"""


@pytest.mark.parametrize(
    ("tracking", "imported"), [([], False), (["tracking=mlflow", "tracking.uri=file:store"], True)]
)
def test_tracking_off_imports_no_mlflow_and_writes_nothing_more(tmp_path, tracking, imported):
    process = subprocess.run(
        [sys.executable, "-c", IMPORTS, *tracking, *SHORT, "output.figures=false"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert process.returncode == 0, process.stderr
    assert (process.stdout.strip().splitlines()[-1] != "[]") == imported
    assert sorted(path.name for path in tmp_path.iterdir()) == sorted(
        ["run", "store"] if imported else ["run"]
    )
    assert sorted(path.name for path in (tmp_path / "run").iterdir()) == ["metrics.json"]


def test_a_blank_experiment_name_is_refused_naming_the_key():
    cfg = load_config(["tracking=mlflow", "tracking.experiment=' '"])
    with pytest.raises(ConfigError) as error:
        build_tracking(cfg.tracking)
    assert str(error.value) == (
        "tracking.experiment = ' ' is not allowed: a non-empty string, or null for the default"
    )
    assert build_tracking(load_config([]).tracking) is None


def test_metrics_json_values_become_metrics_or_tags():
    numbers, tags = metrics_and_tags(
        {"status": "failed", "reason": "", "oracle": False, "x": 2, "big": "inf", "gone": None}
    )
    assert tags == {"status": "failed", "reason": "", "oracle": "False"}
    assert numbers["x"] == 2.0 and numbers["big"] == math.inf and math.isnan(numbers["gone"])
    assert set(numbers) == {"x", "big", "gone"}


def test_config_params_are_the_flattened_config_with_lists_as_json():
    params = config_params(load_config(["actuator.torque_constant_error=[0.05,0.0,-0.05]"]))
    assert params["actuator.torque_constant_error"] == "[0.05, 0.0, -0.05]"
    assert params["tracking.name"] == "none" and params["sim.control_rate"] == "10000.0"
    assert not any(key.startswith("hydra") for key in params)


def test_a_resumed_sweep_continues_its_parent_run(tmp_path, monkeypatch):
    from omegaconf import OmegaConf

    from prr_experiments.cli.tracking import HTTP_DEFAULTS, end_sweep, start_sweep
    from prr_experiments.config.groups.tracking import MlflowSettings

    for name, value in HTTP_DEFAULTS.items():  # what the tracker sets, undone after the test
        monkeypatch.setenv(name, value)
    client = _client((tmp_path / "mlruns").as_uri(), monkeypatch)
    settings = MlflowSettings(uri=(tmp_path / "mlruns").as_uri(), experiment="resumed")
    config = OmegaConf.create(
        {"resume": False, "experiment_name": "x", "hydra": {"overrides": {"task": ["a=1,2"]}}}
    )
    first = start_sweep(settings, config, tmp_path)
    end_sweep(tmp_path, {"runs": 2, "finished": 1, "failed": 0, "unfinished": 1}, None)
    run = client.get_run(first)
    assert run.info.status == "FAILED" and run.data.metrics["unfinished"] == 1
    assert run.data.tags["overrides"] == "a=1,2"
    config.resume = True
    assert start_sweep(settings, config, tmp_path) == first
    assert client.get_run(first).info.status == "RUNNING"
    config.resume = False
    assert start_sweep(settings, config, tmp_path) not in (first, None)
