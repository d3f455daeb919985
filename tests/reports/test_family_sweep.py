"""``experiment=sync_family`` end to end on a small real sweep: the sweep's own callback writes
the family report, whose ratios are the paired medians recomputed from the runs' replicate
files; the preset's grid is every family option on the paper move and the training
conditions."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from tests.cli.conftest import run_cli

CONF = Path(__file__).resolve().parents[2] / "conf"


def test_the_preset_runs_every_law_and_partner_on_the_training_conditions():
    preset = yaml.safe_load((CONF / "experiment" / "sync_family.yaml").read_text())
    params = preset["hydra"]["sweeper"]["params"]
    controllers = params["controller"].split(",")
    assert controllers == [
        "as", "as_diagonal", "cross_coupled", "cross_coupled_diagonal", "contouring",
        "contouring_diagonal", "adaptive", "pd",
    ]  # fmt: skip
    training = sorted(path.stem for path in (CONF / "condition").glob("train_*.yaml"))
    conditions = params["condition"].split(",")
    assert conditions[0] == "paper_move" and sorted(conditions[1:]) == training
    train = yaml.safe_load((CONF / "experiment" / "robustness_train.yaml").read_text())
    # The training study's noise and torque limit, and its population of robots from the same
    # seed (its five robots are the first five of this preset's twenty).
    assert {k: v for k, v in preset["sim"].items() if k != "replicates"} == {
        k: v for k, v in train["sim"].items() if k != "replicates"
    }
    assert preset["sim"]["replicates"] == 20 > train["sim"]["replicates"]
    assert preset["defaults"] == train["defaults"] == [{"override /population": "robots"}]
    assert preset["population"] == train["population"]
    assert preset["report"]["name"] == "sync-family"


def _replicates(sweep: Path, controller: str, condition: str) -> pd.Series:
    for job in sorted(path for path in sweep.iterdir() if (path / ".hydra").is_dir()):
        config = yaml.safe_load((job / ".hydra" / "config.yaml").read_text())
        if config["controller"]["name"] == controller and config["study"]["condition"] == condition:
            rows = pd.read_parquet(job / "replicates.parquet").set_index("replicate")
            return rows["contour_err_rms_mm"]
    raise AssertionError(f"no job for {controller} on {condition}")


@pytest.mark.slow
def test_a_small_family_sweep_writes_its_report(tmp_path):
    process = run_cli(
        [
            "--multirun",
            "experiment=sync_family",
            "controller=cross_coupled,cross_coupled_diagonal,as",
            "condition=train_nominal,train_step_leg1",
            "sim.replicates=3",
            "sim.duration=0.03",
            f"hydra.sweep.dir={tmp_path}/sweep",
        ],
        cwd=tmp_path,
    )
    assert process.returncode == 0, process.stderr
    folder = tmp_path / "reports" / "sync-family"
    markdown = (folder / "report.md").read_text()
    assert markdown.startswith("# Synchronization family: sync-family")
    assert "- **cross_coupled against its partner cross_coupled_diagonal**" in markdown
    assert (folder / "forest-contour_err_rms_mm.png").stat().st_size > 0
    ratios = pd.read_csv(folder / "ratios.csv")
    for condition in ("train_nominal", "train_step_leg1"):
        for a, b in (("cross_coupled", "cross_coupled_diagonal"), ("cross_coupled", "as")):
            law, other = (_replicates(tmp_path / "sweep", c, condition) for c in (a, b))
            expected = float(np.median(law / other.loc[law.index]))
            row = ratios[
                (ratios["comparison"] == f"{a} / {b}")
                & (ratios["cfg.study.condition"] == condition)
                & (ratios["metric"] == "contour_err_rms_mm")
            ]
            assert len(row) == 1 and row["n"].iloc[0] == 3
            assert np.isclose(row["median_ratio"].iloc[0], expected, rtol=1e-12)
