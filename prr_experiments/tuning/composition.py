"""The tuned conditions composed once per study, and each trial's gains set on a copy.

A Hydra composition costs several times a run of a training condition (about 0.2 s, against
a few ms to a few tens of ms a simulation), and a trial differs from the composition of its
condition only in the tuned gains. Each condition is therefore composed once, with the tuned
controller at its documented gains, checked as ``prr-run`` checks its command line, and built
once for its sampled-data bound; a trial copies that composition and sets its
``controller.<gain>`` values, which gives exactly the config Hydra would compose with the
``controller.<gain>=<value>`` overrides added (``tests/tuning/test_composition.py``). The copy
is unpickled from the composition pickled once (OmegaConf configs pickle with their schema
and flags): about 1 ms, against 6-7 ms for ``copy.deepcopy`` of the same config.
"""

from __future__ import annotations

import pickle
from collections.abc import Sequence
from dataclasses import dataclass, field

from omegaconf import DictConfig, OmegaConf

from prr_experiments.config.build import ConfigError
from prr_experiments.control.sampled_limit import lightest_joint_mass
from prr_experiments.experiment import build_experiment, load_config
from prr_experiments.overrides import COMPOSITION_ERRORS, check_overrides, explain
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.search_spaces import SampledDataBound

#: Poses along the reference at which the lightest joint-space mass is sought.
BOUND_POSES = 200


@dataclass(frozen=True)
class ComposedCondition:
    """One tuned condition, composed and built once per study.

    Parameters
    ----------
    overrides : list of str
        The condition's overrides (without the controller).
    label : str
        How messages name it (:func:`condition_label`).
    config : omegaconf.DictConfig
        Its composition with the tuned controller at its documented gains; never modified
        (:meth:`with_gains` copies it).
    bound : SampledDataBound
        Its control period and lightest joint-space mass, which cap the sampled gains.
    """

    overrides: list[str]
    label: str
    config: DictConfig
    bound: SampledDataBound
    _pickled: bytes = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "_pickled", pickle.dumps(self.config, pickle.HIGHEST_PROTOCOL))

    def with_gains(self, gains: dict[str, float]) -> DictConfig:
        """A copy of :attr:`config` with ``controller.<gain>`` set to each of ``gains``
        (floats, SI): the config that composing the condition with ``controller.<gain>=<value>``
        overrides added gives."""
        config = pickle.loads(self._pickled)
        for gain, value in gains.items():
            OmegaConf.update(config, f"controller.{gain}", float(value), merge=False)
        return config


def condition_label(index: int, condition: Sequence[str]) -> str:
    """``#<index> (<overrides>)``: how messages name a condition."""
    return f"#{index} ({' '.join(condition) or 'defaults'})"


def compose(overrides: Sequence[str], label: str) -> DictConfig:
    """The config ``prr-run`` would compose from ``overrides``, checked as it checks them.

    Raises
    ------
    ConditionError
        Naming the condition ``label`` and what is wrong, if the overrides are bad input.
    """
    problem = check_overrides(list(overrides))
    if problem is None:
        try:
            return load_config(list(overrides))
        except COMPOSITION_ERRORS as error:
            problem = explain(error)
    raise ConditionError(f"condition {label} is not allowed: {problem}")


def sampled_data_bound(config: DictConfig) -> SampledDataBound:
    """The control period (s) and the lightest joint-space mass along the reference (kg) of
    the run ``config`` composes: what caps the sampled gains (``docs/controllers.md``).

    Raises
    ------
    ConfigError
        If the config is bad input (the checks of
        :func:`~prr_experiments.experiment.build_experiment`).
    """
    built = build_experiment(config)
    references = built.setup.reference_array
    poses = references[:: max(1, len(references) // BOUND_POSES)]
    return SampledDataBound(
        1.0 / built.settings.control_rate, lightest_joint_mass(built.robot, poses)
    )


def compose_conditions(
    controller: str, conditions: Sequence[Sequence[str]]
) -> list[ComposedCondition]:
    """Every condition composed with ``controller`` and built once, in order.

    Raises
    ------
    ConditionError
        Naming the first condition that is bad input, before any trial runs.
    """
    composed = []
    for index, condition in enumerate(conditions):
        label = condition_label(index, condition)
        config = compose([*condition, f"controller={controller}"], label)
        try:
            bound = sampled_data_bound(config)
        except ConfigError as error:
            raise ConditionError(f"condition {label} is not allowed: {error}") from error
        composed.append(ComposedCondition(list(condition), label, config, bound))
    return composed
