"""Sweeps end to end: aggregation, pairing, failures, progress, interruption, resume."""

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pandas as pd
import pytest

from prr_experiments.cli.callbacks import count_jobs
from prr_experiments.experiment import load_config
from prr_experiments.reports.columns import swept_variables
from prr_experiments.reports.load import collect
from prr_experiments.reports.pairing import pair_controllers
from tests.cli.conftest import BIN, run_cli


@pytest.fixture(scope="module")
def sweep(tmp_path_factory):
    root = tmp_path_factory.mktemp("sweep")
    process = run_cli(
        [
            "--multirun",
            "controller=as,adaptive,pd",
            "payload.mass=0,1",
            "sim.divergence_speed=0.5,100",
            f"hydra.sweep.dir={root}/sweep",
            f"report.out_root={root}/reports",
            "report.name=test",
        ],
        cwd=root,
    )
    assert process.returncode == 0, process.stderr
    return root, process


def test_report_files_and_summary(sweep):
    root, process = sweep
    report = root / "reports" / "test"
    for name in ("summary.csv", "summary.parquet", "report.md", "report.html"):
        assert (report / name).is_file(), name
    summary = pd.read_csv(report / "summary.csv")
    assert len(summary) == 12
    assert sorted(summary["status"].value_counts().items()) == [("completed", 6), ("diverged", 6)]
    assert len(pd.read_parquet(report / "summary.parquet")) == 12
    page = (report / "report.html").read_text()
    assert "data:image/png;base64," in page and 'src="against' not in page  # self-contained
    assert "progress 12/12 runs done, 6 failed [####################] 100 %" in process.stdout
    # Made by the sweep's own command line (from multirun.yaml), not a fixed one.
    made_by = f"Made by `prr-run --multirun hydra.sweep.dir={root}/sweep controller=as,adaptive,pd"
    assert made_by in (report / "report.md").read_text()
    assert "report.name=test` (launcher `basic`)" in (report / "report.md").read_text()


def test_failed_runs_are_listed_with_reasons(sweep):
    root, _ = sweep
    text = (root / "reports" / "test" / "report.md").read_text()
    failures = text.split("## Failed and unfinished runs", 1)[1]
    assert failures.count("| diverged |") == 6
    assert failures.count("diverged at t = ") == 6


def test_pairing_and_benefit_ratios(sweep):
    root, _ = sweep
    frame = collect(root / "sweep").runs
    variables = swept_variables(frame)
    assert "cfg.payload.mass" in variables and "cfg.controller.name" in variables
    pairs = pair_controllers(frame, variables)
    assert len(pairs) == 2  # A-S vs adaptive at payload 0 and 1 (the diverged runs drop out)
    for _, pair in pairs.iterrows():
        ours = json.loads((Path(pair["as run"]) / "metrics.json").read_text())
        theirs = json.loads((Path(pair["adaptive run"]) / "metrics.json").read_text())
        assert (ours["controller"], theirs["controller"]) == ("as", "adaptive")
        config_as = (Path(pair["as run"]) / ".hydra" / "overrides.yaml").read_text()
        config_ad = (Path(pair["adaptive run"]) / ".hydra" / "overrides.yaml").read_text()
        assert config_as.replace("controller=as", "") == config_ad.replace(
            "controller=adaptive", ""
        )
        expected = abs(ours["x_err_max_mm"]) / abs(theirs["x_err_max_mm"])
        assert pair["ratio x max"] == pytest.approx(expected, rel=1e-12)


def test_count_jobs_includes_sweeper_params():
    config = load_config(["experiment=sync_benefit"], return_hydra_config=True)
    assert count_jobs(config) == 288  # 4 controllers (adaptive_matched included) x 72 conditions
    config = load_config(["experiment=gain_sweep"], return_hydra_config=True)
    assert count_jobs(config) == 72  # A-S and its matched partner at each Gamma, K_C, payload


def test_two_sweeps_started_together_do_not_collide(tmp_path):
    command = [str(BIN / "prr-run"), "--multirun", "controller=pd", "report.enabled=false"]
    processes = [
        subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        for _ in range(2)
    ]
    for process in processes:
        assert process.wait(timeout=300) == 0
    sweeps = list((tmp_path / "outputs" / "sweeps").iterdir())
    assert len(sweeps) == 2
    assert all((path / "0" / "metrics.json").is_file() for path in sweeps)


@pytest.mark.slow
def test_interrupted_sweep_reports_finished_runs_and_resumes(tmp_path):
    overrides = [
        "--multirun",
        "controller=as,adaptive",
        "trajectory.speed=1,0.5,0.25,0.2",
        f"hydra.sweep.dir={tmp_path}/sweep",
        "report.enabled=false",
    ]
    process = subprocess.Popen(
        [str(BIN / "prr-run"), *overrides],
        cwd=tmp_path,
        start_new_session=True,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    sweep_dir = tmp_path / "sweep"
    deadline = time.time() + 300
    while len(list(sweep_dir.glob("*/metrics.json"))) < 2:
        assert time.time() < deadline and process.poll() is None
        time.sleep(0.05)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    finished = {
        path.parent.name: path.stat().st_mtime_ns for path in sweep_dir.glob("*/metrics.json")
    }
    assert 2 <= len(finished) < 8
    report = subprocess.run(
        [
            str(BIN / "prr-report"),
            str(sweep_dir),
            "--name",
            "cut",
            "--out-root",
            str(tmp_path / "r"),
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert report.returncode == 0, report.stderr
    summary = pd.read_csv(tmp_path / "r" / "cut" / "summary.csv")
    assert (summary["status"] == "completed").sum() == len(finished)
    assert set(summary["status"]) <= {"completed", "unfinished"}
    # Resume: the same sweep with resume=true runs only what is missing.
    resumed = run_cli([*overrides, "resume=true"], cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert resumed.stdout.count("finished before (completed), skipped") == len(finished)
    after = {path.parent.name: path.stat().st_mtime_ns for path in sweep_dir.glob("*/metrics.json")}
    assert len(after) == 8
    assert all(after[job] == stamp for job, stamp in finished.items())


@pytest.mark.slow
def test_submitit_local_launcher(tmp_path):
    process = run_cli(
        [
            "--multirun",
            "hydra/launcher=submitit_local",
            "controller=as,pd",
            f"hydra.sweep.dir={tmp_path}/sweep",
            f"report.out_root={tmp_path}/reports",
            "report.name=s",
        ],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    statuses = [
        json.loads(p.read_text())["status"] for p in (tmp_path / "sweep").glob("*/metrics.json")
    ]
    assert statuses == ["completed", "completed"]
    assert (tmp_path / "reports" / "s" / "report.md").is_file()


def test_benefit_is_broken_down_by_the_as_gains(tmp_path):
    process = run_cli(
        [
            "--multirun",
            "controller=as",
            "controller.Gamma=0,0.5,2",
            f"hydra.sweep.dir={tmp_path}/sweep",
            f"report.out_root={tmp_path}/r",
            "report.name=g",
        ],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    text = (tmp_path / "r" / "g" / "report.md").read_text()
    assert "| controller.Gamma | pairs |" in text
    assert "controller.Gamma (x: " in text  # named in the main finding
    frame = collect(tmp_path / "sweep").runs
    pairs = pair_controllers(frame, swept_variables(frame))
    ratios = pairs.set_index("controller.Gamma")["ratio x max"]
    assert sorted(ratios.index) == [0.5, 2.0]  # A-S at Gamma = 0 is the plain-adaptive partner
    assert ratios[2.0] < ratios[0.5] < 1.0  # more synchronization, more benefit on this move


def test_resume_reruns_a_job_whose_metrics_are_truncated(tmp_path):
    overrides = [
        "--multirun",
        "controller=pd",
        "controller.K_p=1e5,2e5",
        f"hydra.sweep.dir={tmp_path}/sweep",
        "report.enabled=false",
    ]
    assert run_cli(overrides, cwd=tmp_path).returncode == 0
    truncated = tmp_path / "sweep" / "0" / "metrics.json"
    truncated.write_text(truncated.read_text()[:40])
    resumed = run_cli([*overrides, "resume=true"], cwd=tmp_path)
    assert resumed.returncode == 0, resumed.stderr
    assert resumed.stdout.count("finished before (completed), skipped") == 1
    assert json.loads(truncated.read_text())["status"] == "completed"


def test_as_is_paired_with_plain_and_matched_adaptive(tmp_path):
    """Issue 16: one sweep pairs each A-S run with plain adaptive and with matched adaptive at
    the same A-S gains (overridden the same way in each), and the report shows both."""
    process = run_cli(
        [
            "--multirun",
            "controller=as,adaptive,adaptive_matched",
            "controller.K_e=50.4,2000",
            f"hydra.sweep.dir={tmp_path}/sweep",
            f"report.out_root={tmp_path}/r",
            "report.name=m",
        ],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    frame = collect(tmp_path / "sweep").runs
    pairs = pair_controllers(frame, swept_variables(frame))
    assert len(pairs) == 2
    for _, pair in pairs.iterrows():
        runs = {
            key: json.loads((Path(pair[f"{key} run"]) / "metrics.json").read_text())
            for key in ("as", "adaptive", "matched")
        }
        assert [runs[k]["controller"] for k in runs] == ["as", "adaptive", "adaptive_matched"]
        # The same A-S gains, overridden the same way in each run of the triple.
        assert {run["applied_K_e"] for run in runs.values()} == {pair["controller.K_e"]}
        assert runs["matched"]["feedback_velocity_gain_Nspm"] == pytest.approx(
            runs["as"]["feedback_velocity_gain_Nspm"], rel=1e-14
        )
        assert runs["adaptive"]["applied_K_r"] == 18.0 < runs["matched"]["applied_K_r"]
        expected = abs(runs["as"]["x_err_max_mm"]) / abs(runs["matched"]["x_err_max_mm"])
        assert pair["matched ratio x max"] == pytest.approx(expected, rel=1e-12)
    text = (tmp_path / "r" / "m" / "report.md").read_text()
    assert "## Gain-matched ablation (A-S vs adaptive vs matched adaptive)" in text
    assert "Gain matching (plain adaptive with A-S's e_dot and e gains" in text
    assert "| controller.K_e | axis | pairs | vs adaptive |" in text
