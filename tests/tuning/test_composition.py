"""A trial's config is its condition's composition, made once per study, with the trial's
gains set on a copy of its controller: exactly the config Hydra composes with
``controller.<gain>=<value>`` overrides."""

import math

import numpy as np
import pytest
from omegaconf import DictConfig, ListConfig, OmegaConf

from prr_experiments.experiment import load_config
from prr_experiments.tuning.composition import compose_conditions
from prr_experiments.tuning.conditions import ConditionError, preset_conditions
from prr_experiments.tuning.search_spaces import SEARCH_SPACES


def _random_gains(controller, rng):
    return {
        name: math.exp(rng.uniform(math.log(low), math.log(high)))
        for name, (low, high) in SEARCH_SPACES[controller].items()
    }


def _nodes(node, path=""):
    """Every node's path, node type, value type or schema, and flags, depth first."""
    if not isinstance(node, DictConfig | ListConfig):
        yield path, type(node), type(node._value()), node._is_optional()
        return
    flags = (node._get_flag("struct"), node._get_flag("readonly"), node._is_optional())
    if node._is_none() or node._is_missing():
        yield path, type(node), None, flags
        return
    yield path, type(node), OmegaConf.get_type(node), flags
    keys = node.keys() if isinstance(node, DictConfig) else range(len(node))
    for key in keys:
        yield from _nodes(node._get_node(key), f"{path}.{key}")


def assert_same_config(ours, hydras):
    assert OmegaConf.to_yaml(ours) == OmegaConf.to_yaml(hydras)  # every value, as written
    assert ours == hydras
    assert list(_nodes(ours)) == list(_nodes(hydras))  # every node's type, schema and flags


@pytest.mark.parametrize(
    ("controller", "conditions"),
    [
        ("as", preset_conditions("robustness_train")),
        ("adaptive", [["payload=one_kg", "sim.control_rate=5000"]]),
        ("pd", [["disturbance=white_noise", "sim.replicates=2"], []]),
        ("as", [["controller.variant=lyapunov", "trajectory.speed=0.5"]]),
    ],
)
def test_a_trials_config_is_hydras_composition_with_the_gains(controller, conditions):
    rng = np.random.default_rng(len(conditions))
    composed = compose_conditions(controller, conditions)
    for condition, cached in zip(conditions, composed, strict=True):
        before = OmegaConf.to_yaml(cached.config)
        for _ in range(2):  # two trials in a row: the second sees nothing of the first
            gains = _random_gains(controller, rng)
            overrides = [f"controller.{name}={value!r}" for name, value in gains.items()]
            hydras = load_config([*condition, f"controller={controller}", *overrides])
            # The trial's config: its controller node, and the condition's composition for
            # every other key.
            assert_same_config(cached.controller_with_gains(gains), hydras.controller)
            assert list(cached.config) == list(hydras)
            for key in hydras:
                ours, theirs = cached.config._get_node(key), hydras._get_node(key)
                if key == "controller":
                    continue
                if isinstance(theirs, DictConfig | ListConfig):
                    assert_same_config(ours, theirs)
                else:  # a top-level value: the same value, node type and optionality
                    assert list(_nodes(ours)) == list(_nodes(theirs)) and ours == theirs
        assert OmegaConf.to_yaml(cached.config) == before  # the cached composition untouched
        assert_same_config(cached.config, load_config([*condition, f"controller={controller}"]))


def test_a_bad_condition_is_refused_before_anything_runs():
    with pytest.raises(ConditionError, match=r"condition #1 \(sim.replicate=3\) is not allowed"):
        compose_conditions("pd", [["payload=none"], ["sim.replicate=3"]])
    with pytest.raises(
        ConditionError, match=r"condition #0 \(sim.control_rate=-5\) is not allowed"
    ):
        compose_conditions("pd", [["sim.control_rate=-5"]])
