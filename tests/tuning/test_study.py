import json

import optuna
import pytest

from prr_experiments.cli.tune import main
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.reports.findings import tuned_section
from prr_experiments.reports.load import read_tuned
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.objective import trial_outcome
from prr_experiments.tuning.search_spaces import SEARCH_SPACES
from prr_experiments.tuning.study import TuningSpec, open_study, spec_of, tune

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
    # Resuming it with other conditions, or without the reference, is refused.
    changed = TuningSpec("pd", [["payload=none"]], torque_limit=40.0, reference=["controller=pd"])
    with pytest.raises(ConditionError, match="was created with conditions"):
        open_study(changed, storage, "pd-two")
    unnormalized = TuningSpec("pd", [c.split() for c in CONDITIONS], torque_limit=40.0)
    with pytest.raises(ConditionError, match="was created with reference = \\['controller=pd'\\]"):
        open_study(unnormalized, storage, "pd-two")


def test_one_condition_is_the_one_element_list_of_conditions(tmp_path):
    """The single-condition mode is the many-condition objective on one condition: its value
    is the metric prr-run writes, and normalized by a reference, the same trials' values are
    that metric over the reference's."""
    storage = f"sqlite:///{tmp_path}/tune.db"
    condition = ["payload=one_kg"]
    raw = tune(TuningSpec("pd", [condition], torque_limit=40.0), 3, storage, "raw", seed=3)
    spec = TuningSpec("pd", [condition], torque_limit=40.0, reference=["controller=pd"])
    normalized = tune(spec, 3, storage, "normalized", seed=3)
    (reference,) = _replicate_errors([*condition, "controller=pd"])
    assert normalized.user_attrs["reference_errors"] == [[reference]]
    for one, listed in zip(raw.trials, normalized.trials, strict=True):
        assert one.params == listed.params  # the same sampler, bounds and seed
        gains = [f"controller.{k}={v!r}" for k, v in one.params.items()]
        assert [one.value] == _replicate_errors([*condition, "controller=pd", *gains])
        assert listed.value == one.value / reference
        assert trial_outcome(listed)["normalized_errors"] == [listed.value]
    assert raw.study_name == "raw" and spec_of(raw).one_condition
    assert not spec_of(normalized).one_condition


def test_a_one_condition_study_refuses_other_overrides_and_reads_old_studies(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    tune(TuningSpec("pd", [["payload=one_kg"]]), 1, storage, "one", seed=0)
    with pytest.raises(
        ConditionError, match=r"was created with conditions = \[\['payload=one_kg'\]\]"
    ):
        open_study(TuningSpec("pd", [["payload=none"]]), storage, "one")
    # A single-condition study made before the two modes were one kept only its overrides.
    old = optuna.create_study(study_name="old", storage=storage)
    for key, value in {
        "controller": "pd",
        "overrides": ["payload=one_kg"],
        "objective": "position_err_rms_mm",
        "torque_limit_Nm": 25.0,
    }.items():
        old.set_user_attr(key, value)
    assert spec_of(old) == TuningSpec("pd", [["payload=one_kg"]], torque_limit=25.0)
    study, _ = open_study(TuningSpec("pd", [["payload=one_kg"]], torque_limit=25.0), storage, "old")
    assert study.study_name == "old"
