"""The sampled-data cap of every trial: no trial of a study, on one condition or several,
proposes gains whose limit ratio (the numerical sampled-data limit at each condition's worst
pose) exceeds the tuning margin on any of its conditions."""

import math

import optuna
import pytest

from prr_experiments.control.sampled_limit import TUNING_MARGIN
from prr_experiments.tuning.composition import compose_conditions
from prr_experiments.tuning.conditions import preset_conditions
from prr_experiments.tuning.objective import propose_gains, trial_outcome
from prr_experiments.tuning.sampled_cap import trial_ratio
from prr_experiments.tuning.search_spaces import SEARCH_SPACES
from prr_experiments.tuning.study import TuningSpec, tune

TRIALS = 80  # TPE's 10 random start-up trials, then 70 of its own


@pytest.fixture(scope="module")
def study_conditions():
    """The robustness study's training conditions (all eight at 10 kHz, on the same robot),
    the first alone, and conditions at three rates and on two moves."""
    several = preset_conditions("robustness_train")
    mixed = [["sim.control_rate=2500"], ["sim.control_rate=5000", "condition=circle_nominal"], []]
    return {"several": several, "one": several[:1], "mixed": mixed}


@pytest.mark.parametrize("controller", ["as", "adaptive", "pd"])
@pytest.mark.parametrize("conditions", ["one", "several", "mixed"])
def test_a_real_sampler_never_proposes_gains_above_the_cap(
    study_conditions, controller, conditions
):
    composed = compose_conditions(controller, study_conditions[conditions])
    bounds = [condition.bound for condition in composed]
    space = SEARCH_SPACES[controller]
    # Uncapped, the ranges reach past the limit (twice it): the cap keeps trials stable.
    assert trial_ratio(controller, {k: high for k, (_, high) in space.items()}, bounds) > 2
    study = optuna.create_study(sampler=optuna.samplers.TPESampler(seed=3))
    ratios = []
    for _ in range(TRIALS):
        trial = study.ask()
        gains = propose_gains(trial, controller, bounds)
        assert gains == trial.params
        for name, value in gains.items():
            assert space[name][0] <= value <= space[name][1], name
        ratios.append(trial_ratio(controller, gains, bounds))
        # Reward large gains, so that TPE presses against the caps.
        study.tell(trial, -sum(math.log(value) for value in gains.values()))
    assert max(ratios) <= TUNING_MARGIN * (1 + 1e-9)
    assert max(ratios) > 0.5 * TUNING_MARGIN  # the caps were reached for, not avoided


@pytest.mark.parametrize("reference", [None, ["controller=pd"]])
def test_every_trial_of_a_study_respects_the_cap_of_each_condition(tmp_path, reference):
    # At 1 and 2 kHz PD's K_d range (10 to 1e6 N s/m) is 20 times past the limit at its top:
    # random gains from the raw ranges would exceed it in most trials.
    conditions = [["sim.control_rate=1000"], ["payload=one_kg", "sim.control_rate=2000"]]
    spec = TuningSpec("pd", conditions, reference=reference)
    study = tune(spec, 6, f"sqlite:///{tmp_path}/tune.db", seed=1)
    bounds = [condition.bound for condition in compose_conditions("pd", conditions)]
    assert trial_ratio("pd", {"K_p": 1e3, "K_d": 1e6}, bounds) > 10
    assert len(study.trials) == 6
    for trial in study.trials:
        assert trial_ratio("pd", trial.params, bounds) <= TUNING_MARGIN * (1 + 1e-9)
        assert trial_outcome(trial)["status"] == "completed"
