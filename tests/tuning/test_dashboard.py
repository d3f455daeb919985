"""What optuna-dashboard shows of a prr-tune study, read back as the dashboard reads it."""

import math

import optuna
import pytest

from prr_experiments.control.sampled_limit import TUNING_MARGIN
from prr_experiments.tuning.composition import compose_conditions
from prr_experiments.tuning.sampled_cap import trial_ratio
from prr_experiments.tuning.search_spaces import SAMPLING_ORDER, SEARCH_SPACES
from prr_experiments.tuning.study import TuningSpec, tune

CONDITION = ["payload=one_kg"]


def test_a_study_carries_what_was_tuned_and_its_capped_ranges(tmp_path):
    storage = f"sqlite:///{tmp_path}/tune.db"
    tune(TuningSpec("pd", [CONDITION], torque_limit=25.0), 2, storage, "pd-dash", seed=7)
    study = optuna.load_study(study_name="pd-dash", storage=storage)
    attrs = study.user_attrs
    assert attrs["controller"] == "pd" and attrs["conditions"] == [CONDITION]
    assert attrs["torque_limit_Nm"] == 25.0 and attrs["objective"] == "position_err_rms_mm"
    assert attrs["sampler_seed"] == 7 and study.metric_names == ["position_err_rms_mm"]
    assert attrs["search_ranges"] == {k: list(v) for k, v in SEARCH_SPACES["pd"].items()}
    assert attrs["sampling_order"] == list(SAMPLING_ORDER["pd"])
    cap = attrs["stability_cap"]
    assert cap["margin"] == TUNING_MARGIN and "sampled-data limit ratio" in cap["description"]
    bounds = [condition.bound for condition in compose_conditions("pd", [CONDITION])]
    defaults = study.trials[0].params  # the first trial is the documented gains
    assert cap["default_gains_ratio"] == pytest.approx(trial_ratio("pd", defaults, bounds))
    lows = {gain: low for gain, (low, _) in SEARCH_SPACES["pd"].items()}
    for gain, (low, high) in cap["capped_ranges"].items():
        assert low == lows[gain] and high <= SEARCH_SPACES["pd"][gain][1]
        # A cap inside the range is where the ratio, the other gains at their lows, is the margin.
        if high < SEARCH_SPACES["pd"][gain][1]:
            ratio = trial_ratio("pd", {**lows, gain: high}, bounds)
            assert math.isclose(ratio, TUNING_MARGIN, rel_tol=1e-6)
    for trial in study.trials[1:]:
        for gain, value in trial.params.items():
            assert value <= cap["capped_ranges"][gain][1]
