import pandas as pd

from prr_experiments.reports.pairing import pair_replicates
from prr_experiments.reports.replicates import replicate_rows


def _run(tmp_path, name, controller, status, replicates, **metrics):
    run_dir = tmp_path / name
    run_dir.mkdir()
    return {
        "job": name,
        "run_dir": str(run_dir),
        "status": status,
        "reason": "" if status == "completed" else "bad gain",
        "cfg.controller.name": controller,
        "cfg.sim.replicates": replicates,
        **metrics,
    }


def test_replicates_of_replicated_single_and_failed_runs(tmp_path):
    runs = pd.DataFrame(
        [
            _run(tmp_path, "0", "as", "completed", 3, err=2.0),
            _run(tmp_path, "1", "pd", "invalid_config", 3),
            _run(tmp_path, "2", "adaptive", "completed", 1, err=5.0),
        ]
    )
    table = pd.DataFrame(
        {
            "replicate": [0, 1, 2],
            "sensor_seed": [0, 1, 2],
            "status": "completed",
            "reason": "",
            "err": [1.0, 2.0, 3.0],
        }
    )
    table.to_parquet(tmp_path / "0" / "replicates.parquet")
    rows = replicate_rows(runs)
    assert rows["job"].tolist() == ["0", "0", "0", "1", "1", "1", "2"]
    assert rows["replicate"].tolist() == [0, 1, 2, 0, 1, 2, 0]
    # Replicate metrics come from the parquet, not from the run's median.
    assert rows["err"].tolist()[:3] == [1.0, 2.0, 3.0] and rows["err"].iloc[6] == 5.0
    assert rows["status"].tolist()[3:6] == ["invalid_config"] * 3
    assert (rows["cfg.controller.name"] == ["as"] * 3 + ["pd"] * 3 + ["adaptive"]).all()
    # The failed run's replicates are partners, excluded with its reason.
    paired = pair_replicates(
        rows,
        rows["cfg.controller.name"] == "as",
        rows["cfg.controller.name"] == "pd",
        [],
        ["err"],
    )
    assert paired.pairs.empty
    assert paired.excluded["reason"].tolist() == ["B invalid_config: bad gain"] * 3
