"""A trial's run is its condition's run built once, with only the controller built again
(:func:`~prr_experiments.experiment.with_controller_of`) from a copy of the composition's
controller node: it must be the run that building the trial's config afresh gives, bit for
bit, for every kind of condition a study tunes on, and its metrics the ones ``prr-run``
writes."""

import math

import numpy as np
import pytest

from prr_experiments.experiment import build_experiment, load_config, with_controller_of
from prr_experiments.metrics import run_metrics
from prr_experiments.sim import execute_replicates
from prr_experiments.tuning.composition import compose_conditions
from prr_experiments.tuning.conditions import preset_conditions
from prr_experiments.tuning.runs import run_condition, run_trial, trial_metrics
from prr_experiments.tuning.search_spaces import SEARCH_SPACES
from tests.tuning.test_composition import assert_same_config


def _random_gains(controller, rng):
    return {
        name: math.exp(rng.uniform(math.log(low), math.log(high)))
        for name, (low, high) in SEARCH_SPACES[controller].items()
    }


def _assert_same_record(ours, fresh, path="params"):
    """Two records (NamedTuples of arrays, numbers, nested records) equal to the bit."""
    assert type(ours) is type(fresh), path
    if hasattr(ours, "_fields"):
        for name in ours._fields:
            _assert_same_record(getattr(ours, name), getattr(fresh, name), f"{path}.{name}")
    else:
        assert np.array_equal(np.asarray(ours), np.asarray(fresh), equal_nan=True), path


@pytest.mark.parametrize(
    ("controller", "conditions"),
    [
        ("as", preset_conditions("robustness_train")[:3]),  # a population of robots
        ("cross_coupled", [["condition=train_payload_1kg", "population=robots"]]),
        ("contouring", [["condition=train_lag", "sim.replicates=2"]]),
        ("pd", [["estimator=oracle", "sim.torque_limit=2.0"]]),
        # A random model error: each replicate has a controller of its own.
        ("adaptive", [["mismatch=parameters", "mismatch.random=true", "sim.replicates=3"]]),
    ],
)
def test_a_trials_run_is_the_run_built_afresh_bit_for_bit(controller, conditions):
    rng = np.random.default_rng(3)
    for condition in compose_conditions(controller, conditions):
        for _ in range(2):  # two trials in a row: the second sees nothing of the first
            gains = _random_gains(controller, rng)
            overrides = [f"controller.{name}={value!r}" for name, value in gains.items()]
            config = load_config([*condition.overrides, f"controller={controller}", *overrides])
            node = condition.controller_with_gains(gains)
            assert_same_config(node, config.controller)
            fresh = build_experiment(config)
            ours = with_controller_of(condition.built, node)
            assert len(ours.setup.replicates) == len(fresh.setup.replicates)
            for mine, theirs in zip(ours.setup.replicates, fresh.setup.replicates, strict=True):
                _assert_same_record(mine.params, theirs.params)
                _assert_same_record(mine.controller.params, theirs.controller.params, "own")
            _assert_same_record(ours.setup.params, fresh.setup.params)
            result = run_trial(condition, gains, "position_err_rms_mm")
            assert result.status == "completed", result.reason
            expected = run_condition(config, "position_err_rms_mm")
            assert (result.errors, result.torque_max_Nm, result.maxima) == (
                expected.errors,
                expected.torque_max_Nm,
                expected.maxima,
            )
        # The condition's own run is never changed by the trials built from it.
        _assert_same_record(
            condition.built.setup.params, build_experiment(condition.config).setup.params
        )


def test_a_bad_gain_is_the_trials_invalid_config_with_the_checks_message():
    (condition,) = compose_conditions("pd", [[]])
    config = load_config(["controller=pd", "controller.K_p=-1.0", "controller.K_d=100.0"])
    result = run_trial(condition, {"K_p": -1.0, "K_d": 100.0}, "position_err_rms_mm")
    expected = run_condition(config, "position_err_rms_mm")
    assert result.status == expected.status == "invalid_config"
    assert result.reason == expected.reason and "controller.K_p" in result.reason


@pytest.mark.parametrize("objective", ["position_err_rms_mm", "contour_err_rms_mm", "e2_max_mm"])
def test_a_trials_metrics_are_run_metrics_values(objective):
    (condition,) = compose_conditions("as", [["condition=train_coulomb_unequal"]])
    built = with_controller_of(condition.built, condition.controller_with_gains({"K_r": 25.0}))
    for result in execute_replicates(built.setup)[:2]:
        ours, every = trial_metrics(result, objective), run_metrics(result)
        assert objective in ours and "torque_max_Nm" in ours and "x_err_max_mm" in ours
        assert ours == {key: every[key] for key in ours}
