"""The tuned conditions composed and built once per study, and each trial's gains set on a
copy of the controller's config.

A Hydra composition costs several times a run of a training condition (about 0.2 s, against
a few ms to a few tens of ms a simulation), and a trial differs from the composition of its
condition only in the tuned gains. Each condition is therefore composed once, with the tuned
controller at its documented gains, checked as ``prr-run`` checks its command line, and built
once (:attr:`ComposedCondition.built`), which also gives its sampled-data bound
(:mod:`.sampled_cap`). A trial copies the composition's controller node and sets its
``controller.<gain>`` values (:meth:`ComposedCondition.controller_with_gains`): the node
Hydra would compose with the ``controller.<gain>=<value>`` overrides added, the rest of
that composition being the condition's own (``tests/tuning/test_composition.py``). Its run is
the condition's run with only the controller built again
(:func:`~prr_experiments.experiment.with_controller_of`; bit for bit the run built from
Hydra's composition afresh, ``tests/tuning/test_runs.py``): the rest (the reference and its
checks, the plants of the population's robots) does not depend on the gains and cost most
of a trial's time beyond its simulations.
"""

from __future__ import annotations

import copy
from collections.abc import Sequence
from dataclasses import dataclass, field

from omegaconf import DictConfig, OmegaConf

from prr_experiments.control.sampled_stability import operating_points
from prr_experiments.experiment import BuiltExperiment, build_experiment, load_config
from prr_experiments.overrides import COMPOSITION_ERRORS, check_overrides, explain
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.sampled_cap import ConditionBound, condition_bound
from prr_experiments.tuning.search_spaces import SEARCHED_BASE

#: Poses along the reference among which each condition's worst one is sought.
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
        (:meth:`controller_with_gains` copies its controller).
    bound : ConditionBound
        The controller's settings and the worst pose, which cap the sampled gains.
    built : BuiltExperiment
        The run ``config`` builds; a trial builds only its controller again.
    """

    overrides: list[str]
    label: str
    config: DictConfig
    bound: ConditionBound
    built: BuiltExperiment = field(repr=False, compare=False)

    def controller_with_gains(self, gains: dict[str, float]) -> DictConfig:
        """A copy of :attr:`config`'s ``controller`` node with each of ``gains`` set (floats,
        SI): the ``controller`` of the config that composing the condition with
        ``controller.<gain>=<value>`` overrides added gives. The rest of the config is not
        copied: a trial's run does not read it again
        (:func:`~prr_experiments.experiment.with_controller_of`). The copy keeps the
        composition as its parent (never written), so it reads its flags from there."""
        controller = copy.deepcopy(self.config.controller)
        for gain, value in gains.items():
            controller[gain] = float(value)
        return controller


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


def sampled_data_bound(config: DictConfig, built: BuiltExperiment) -> ConditionBound:
    """What caps the sampled gains on the run ``config`` composes (``built``, its
    :func:`~prr_experiments.experiment.build_experiment`): its controller's settings
    and, among :data:`BOUND_POSES` poses of its reference, the worst one for the controller
    at its documented gains (``docs/controllers.md``, "In prr-tune"). The plant is the
    robot without a payload (a payload only adds mass, which raises the limit) and the model
    the controller's own.

    Raises
    ------
    ValueError
        If the controller has no linearized feedback, or is a composed law on a base its
        search space does not hold (:data:`~.search_spaces.SEARCHED_BASE`).
    """
    references = built.setup.reference_array
    poses = references[:: max(1, len(references) // BOUND_POSES)]
    controller = built.controller
    points = operating_points(
        built.robot,
        controller.model,
        poses,
        controller.control_period,
        controller.params.theta_nominal,
    )
    settings = OmegaConf.to_container(config.controller, resolve=True)
    name = settings.pop("name")
    base = SEARCHED_BASE.get(name)
    if base is not None and settings["base"] != base:
        raise ValueError(
            f"controller.base = {settings['base']!r} is not allowed for tuning {name}: its search "
            f"space holds the gains of base {base!r} (allowed: {base!r})"
        )
    return condition_bound(name, settings, points)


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
            built = build_experiment(config)
            bound = sampled_data_bound(config, built)
        except ValueError as error:  # a ConfigError, or a law without a linearized feedback
            raise ConditionError(f"condition {label} is not allowed: {error}") from error
        composed.append(ComposedCondition(list(condition), label, config, bound, built))
    return composed
