import json

import optuna
import pytest

from prr_experiments.cli.tune import main
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.reports.findings import tuned_section
from prr_experiments.reports.load import read_tuned
from prr_experiments.search_spaces import SEARCH_SPACES
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.study import tune_conditions

# Two tiny conditions (the paper's 30 ms run): one deterministic, one with two noise
# replicates at 5 kHz.
CONDITIONS = ["payload=one_kg", "disturbance=white_noise sim.replicates=2 sim.control_rate=5000"]


def _replicate_errors(overrides):
    """The objective metric of each replicate, straight from run_experiment."""
    outcome = run_experiment(load_config(overrides))
    rows = outcome.replicate_metrics or [outcome.metrics]
    assert all(row["status"] == "completed" for row in rows)
    return [row["position_err_rms_mm"] for row in rows]


def test_objective_is_the_mean_normalized_error_and_the_study_resumes(tmp_path, capsys):
    storage = f"sqlite:///{tmp_path}/tune.db"
    arguments = ["--controller", "pd", "--storage", storage, "--study", "pd-two"]
    arguments += [f"--condition={c}" for c in CONDITIONS] + ["--report", str(tmp_path)]
    main([*arguments, "--trials", "3", "--torque-limit", "40"])
    printed = capsys.readouterr().out
    assert "3 trials, 2 conditions" in printed
    entry = json.loads((tmp_path / "tuned.json").read_text())["pd"]
    assert entry["trials"] == 3 and entry["sampler_seed"] == 0
    assert entry["conditions"] == [c.split() for c in CONDITIONS]
    assert entry["reference"] == ["controller=pd"]
    assert entry["overrides"] == [f"2 conditions: {CONDITIONS[0]} | {CONDITIONS[1]}"]

    # Recompute the best trial's objective independently: each replicate's error with the
    # tuned gains over the reference's (PD at its documented gains), averaged per condition,
    # then over the two conditions.
    gains = [f"controller.{k}={v!r}" for k, v in entry["gains"].items()]
    per_condition = []
    for condition in entry["conditions"]:
        tuned = _replicate_errors([*condition, "controller=pd", *gains])
        reference = _replicate_errors([*condition, "controller=pd"])
        assert len(tuned) == len(reference) == (2 if "sim.replicates=2" in condition else 1)
        ratios = [abs(a) / abs(b) for a, b in zip(tuned, reference, strict=True)]
        per_condition.append(sum(ratios) / len(ratios))
    assert entry["normalized_errors"] == pytest.approx(per_condition, rel=1e-12)
    assert entry["value"] == pytest.approx(sum(per_condition) / 2, rel=1e-12)
    # The first trial is PD's documented gains, the reference itself: exactly 1.
    study = optuna.load_study(study_name="pd-two", storage=storage)
    assert study.trials[0].params == {"K_p": 2.0e5, "K_d": 2.0e3}
    assert study.trials[0].value == pytest.approx(1.0, rel=1e-12)
    assert entry["metrics"]["torque_max_Nm"] <= 40.0
    # Gains at the edge of their ranges are flagged; the report reads the entry.
    for gain, edge in entry["edges"].items():
        low, high = SEARCH_SPACES["pd"][gain]
        assert (
            entry["gains"][gain] < 1.25 * low
            if edge == "low"
            else entry["gains"][gain] > high / 1.25
        )
    assert tuned_section(read_tuned(tmp_path / "tuned.json")).blocks[-1]["controller"].tolist() == [
        "pd"
    ]

    # The same command resumes the study: two more trials, the same reference errors.
    references = study.user_attrs["reference_errors"]
    main([*arguments, "--trials", "2", "--torque-limit", "40"])
    resumed = optuna.load_study(study_name="pd-two", storage=storage)
    assert len(resumed.trials) == 5
    first = [t.params for t in resumed.trials[:3]]
    assert all(t.params not in first for t in resumed.trials[3:])  # new points, not repeats
    assert resumed.user_attrs["reference_errors"] == references
    assert json.loads((tmp_path / "tuned.json").read_text())["pd"]["trials"] == 5
    # Resuming it with other conditions is refused.
    with pytest.raises(ConditionError, match="was created with conditions"):
        tune_conditions("pd", [["payload=none"]], 1, storage, "pd-two", torque_limit=40.0)
