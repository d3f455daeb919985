"""The Optuna study of a multi-condition tuning: every trial runs the controller with the
sampled gains on every training condition, and scores the mean normalized error of
:mod:`prr_experiments.tuning.objective` under one torque limit for all conditions.

The reference errors (the denominators) are simulated once, when the study is created, and
kept in the study's SQLite storage with the conditions; resuming the study reuses them, and
resuming it with other conditions, another controller, objective, torque limit or reference
is refused. Each controller gets the budget and the sampler seed it is given (``prr-tune``
gives every controller the same ``--trials`` and ``--seed``; both are recorded).
"""

from __future__ import annotations

import copy
import hashlib
import json
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import optuna
from omegaconf import DictConfig, OmegaConf

from prr_experiments.cli.overrides import COMPOSITION_ERRORS, check_overrides, explain
from prr_experiments.cli.tune import PENALTY
from prr_experiments.config.build import ConfigError
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.io import write_json
from prr_experiments.metrics import objective_names
from prr_experiments.search_spaces import SEARCH_SPACES, edge_of_range
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.objective import (
    check_references,
    mean_normalized_error,
    normalized_errors,
)
from prr_experiments.tuning.sampling import reseed

#: The reference controller's overrides, unless another is given: PD at its documented gains
#: (no estimator, no adaptation: the same denominator whatever is tuned).
DEFAULT_REFERENCE = ("controller=pd",)
#: The signed maxima kept for the report, as the largest magnitude over the conditions.
SIGNED_MAXIMA = ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg")
NORMALIZATION = (
    "mean over conditions of the mean over replicates of |{objective}| divided by the "
    "reference controller's ({reference}) on the same condition and seeds"
)
#: The label of conditions given as override sets (not a preset).
OVERRIDE_SETS = "conditions"
#: Study attributes that must not change when a study is resumed.
FIXED_ATTRIBUTES = ("controller", "conditions", "reference", "objective", "torque_limit_Nm")


@dataclass(frozen=True)
class ConditionResult:
    """One controller on one condition, over its replicates.

    Parameters
    ----------
    status : str
        ``completed`` when every replicate completed, else the first failure's status.
    reason : str
        Why it did not complete (empty when it did).
    errors : list of float
        The objective metric of each replicate, in replicate order.
    torque_max_Nm : float
        The peak motor torque over every replicate (N*m).
    metrics : dict
        The run's metrics (medians over the replicates for a replicated run).
    """

    status: str
    reason: str
    errors: list[float]
    torque_max_Nm: float
    metrics: dict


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


def with_gains(config: DictConfig, gains: dict[str, float]) -> DictConfig:
    """A copy of ``config`` with the controller's gains set to ``gains``: the config that
    composing it again with ``controller.<gain>=<value>`` overrides gives, without paying for
    a Hydra composition per trial and condition (it costs several times a paper run)."""
    config = copy.deepcopy(config)
    for gain, value in gains.items():
        OmegaConf.update(config, f"controller.{gain}", float(value), merge=False)
    return config


def run_condition(config: DictConfig, objective: str) -> ConditionResult:
    """Run ``prr-run``'s experiment for ``config`` and read its replicates.

    Raises
    ------
    ConfigError
        If the config is bad input (the checks of
        :func:`~prr_experiments.experiment.run_experiment`).
    """
    outcome = run_experiment(config)
    replicates = outcome.replicate_metrics or [outcome.metrics]
    failed = [row for row in replicates if row["status"] != "completed"]
    if failed:
        return ConditionResult(
            outcome.metrics["status"], outcome.metrics["reason"], [], math.inf, outcome.metrics
        )
    errors = [float(row[objective]) for row in replicates]
    torque = max(float(row["torque_max_Nm"]) for row in replicates)
    return ConditionResult("completed", "", errors, torque, outcome.metrics)


def condition_label(index: int, condition: Sequence[str]) -> str:
    """``#<index> (<overrides>)``: how messages name a condition."""
    return f"#{index} ({' '.join(condition) or 'defaults'})"


def reference_errors(
    conditions: Sequence[Sequence[str]], reference: Sequence[str], objective: str
) -> list[list[float]]:
    """The reference controller's ``objective`` on every condition, per replicate.

    Raises
    ------
    ConditionError
        If a condition is bad input, or the reference fails on it or has a zero error there.
    """
    errors = []
    for index, condition in enumerate(conditions):
        label = condition_label(index, condition)
        try:
            result = run_condition(compose([*condition, *reference], label), objective)
        except ConfigError as error:
            raise ConditionError(f"condition {label} is not allowed: {error}") from error
        if result.status != "completed":
            raise ConditionError(
                f"the reference ({' '.join(reference)}) {result.status} on condition {label}: "
                f"{result.reason}; it cannot normalize that condition (choose another "
                "--reference, or leave the condition out)"
            )
        errors.append(result.errors)
    try:
        check_references(errors, [condition_label(i, c) for i, c in enumerate(conditions)])
    except ValueError as error:
        raise ConditionError(str(error)) from error
    return errors


def _largest_magnitude(values: list[float]) -> float:
    return max(values, key=abs)


def sample_gains(controller: str, trial: optuna.Trial) -> dict[str, float]:
    """The trial's gains, log-uniform in the controller's search ranges."""
    return {
        name: trial.suggest_float(name, low, high, log=True)
        for name, (low, high) in SEARCH_SPACES[controller].items()
    }


def make_objective(
    controller: str,
    conditions: list[list[str]],
    references: list[list[float]],
    objective: str,
    torque_limit: float,
):
    """The Optuna objective: the mean normalized error over ``conditions``, with the torque
    excess over every condition and replicate as the constraint (feasible when <= 0).

    Each condition is composed once here (a bad one raises :class:`ConditionError` before
    any trial); a trial sets its gains on copies."""
    bases = [
        compose([*condition, f"controller={controller}"], condition_label(index, condition))
        for index, condition in enumerate(conditions)
    ]

    def evaluate(trial: optuna.Trial) -> float:
        gains = sample_gains(controller, trial)
        results = []
        for index, (condition, base) in enumerate(zip(conditions, bases, strict=True)):
            try:
                result = run_condition(with_gains(base, gains), objective)
            except ConfigError as error:
                result = ConditionResult("invalid_config", str(error), [], math.inf, {})
            if result.status != "completed":
                # One failed condition fails the trial; the rest are not run.
                trial.set_user_attr("status", result.status)
                trial.set_user_attr(
                    "reason", f"condition {condition_label(index, condition)}: {result.reason}"
                )
                trial.set_user_attr("torque_excess_Nm", PENALTY)
                trial.set_constraint("torque_excess_Nm", PENALTY)
                return PENALTY
            results.append(result)
        errors = [result.errors for result in results]
        torque = max(result.torque_max_Nm for result in results)
        excess = torque - torque_limit
        trial.set_user_attr("status", "completed")
        trial.set_user_attr("torque_excess_Nm", excess)
        trial.set_constraint("torque_excess_Nm", excess)
        trial.set_user_attr("torque_max_Nm", torque)
        trial.set_user_attr("normalized_errors", normalized_errors(errors, references).tolist())
        trial.set_user_attr("errors", errors)
        for key in SIGNED_MAXIMA:
            trial.set_user_attr(key, _largest_magnitude([r.metrics[key] for r in results]))
        return mean_normalized_error(errors, references)

    return evaluate


def study_name(
    controller: str,
    conditions: Sequence[Sequence[str]],
    reference: Sequence[str],
    objective: str,
    torque_limit: float,
    label: str,
) -> str:
    """A name that changes with anything that changes the objective (a digest of the
    conditions and the reference), so that another set of conditions starts a new study."""
    digest = hashlib.sha1(
        json.dumps([list(map(list, conditions)), list(reference)]).encode()
    ).hexdigest()[:10]
    return f"{controller}-{objective}-{torque_limit:g}Nm-{label}-{digest}"


def _check_resumed(study: optuna.Study, expected: dict) -> None:
    for key in FIXED_ATTRIBUTES:
        if study.user_attrs[key] != expected[key]:
            raise ConditionError(
                f"study {study.study_name!r} was created with {key} = "
                f"{study.user_attrs[key]!r}, not {expected[key]!r}: resume it with the same "
                "settings, or give another --study"
            )


def tune_conditions(
    controller: str,
    conditions: list[list[str]],
    trials: int,
    storage: str,
    name: str | None = None,
    objective: str = "position_err_rms_mm",
    torque_limit: float = math.inf,
    seed: int = 0,
    reference: Sequence[str] = DEFAULT_REFERENCE,
    label: str = OVERRIDE_SETS,
) -> optuna.Study:
    """Run (or resume) the multi-condition study of ``controller`` and return it.

    Parameters
    ----------
    controller : str
        A key of :data:`~prr_experiments.search_spaces.SEARCH_SPACES`.
    conditions : list of list of str
        The training conditions (:mod:`prr_experiments.tuning.conditions`).
    trials : int
        Trials to add (the first trial of a new study is the documented default gains).
    storage : str
        Optuna storage URL (``sqlite:///...``).
    name : str or None
        Study name; None: :func:`study_name`.
    objective : str
        The metric normalized and averaged.
    torque_limit : float
        Peak motor torque allowed on every condition and replicate (N*m).
    seed : int
        Seed of the TPE sampler.
    reference : sequence of str
        The reference controller's overrides.
    label : str
        What the conditions are called in the default name (the preset's name).

    Raises
    ------
    ConditionError
        If the controller, the objective or a condition is not allowed, the reference cannot
        normalize a condition, or a resumed study was created with other settings.
    """
    if controller not in SEARCH_SPACES:
        raise ConditionError(
            f"controller = {controller!r} is not allowed; allowed: {list(SEARCH_SPACES)}"
        )
    if objective not in objective_names():
        raise ConditionError(
            f"objective = {objective!r} is not allowed; allowed: {objective_names()}"
        )
    if not conditions:
        raise ConditionError("no training condition: at least one")
    conditions = [list(condition) for condition in conditions]
    reference = list(reference)
    name = name or study_name(controller, conditions, reference, objective, torque_limit, label)
    study = optuna.create_study(
        study_name=name, storage=storage, direction="minimize", load_if_exists=True
    )
    reseed(study, seed)
    expected = {
        "controller": controller,
        "conditions": conditions,
        "reference": reference,
        "objective": objective,
        "torque_limit_Nm": torque_limit,
    }
    if "reference_errors" in study.user_attrs:
        _check_resumed(study, expected)
    else:
        references = reference_errors(conditions, reference, objective)
        for key, value in expected.items():
            study.set_user_attr(key, value)
        study.set_user_attr("reference_errors", references)
        study.set_user_attr("label", label)
        study.set_user_attr("sampler_seed", seed)
        study.set_user_attr(
            "normalization",
            NORMALIZATION.format(objective=objective, reference=" ".join(reference)),
        )
    if not any(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials):
        # Start from the documented defaults, so the best can only improve on them.
        defaults = load_config([f"controller={controller}"]).controller
        study.enqueue_trial({key: float(defaults[key]) for key in SEARCH_SPACES[controller]})
    evaluate = make_objective(
        controller, conditions, study.user_attrs["reference_errors"], objective, torque_limit
    )
    study.optimize(evaluate, n_trials=trials)
    return study


def edges(controller: str, gains: dict[str, float]) -> dict[str, str]:
    """The gains at an edge of their search range: gain -> ``"low"`` or ``"high"``
    (:func:`~prr_experiments.search_spaces.edge_of_range`)."""
    flagged = {gain: edge_of_range(controller, gain, value) for gain, value in gains.items()}
    return {gain: edge for gain, edge in flagged.items() if edge is not None}


def conditions_text(conditions: Sequence[Sequence[str]], label: str) -> str:
    """The conditions in one line: the preset's name, or each override set."""
    if label != OVERRIDE_SETS:
        return f"{len(conditions)} conditions of experiment={label}"
    return f"{len(conditions)} conditions: " + " | ".join(
        " ".join(c) or "defaults" for c in conditions
    )


def record_conditions(
    report_dir: Path, study: optuna.Study, best: optuna.trial.FrozenTrial
) -> Path:
    """Add this controller's best to ``<report_dir>/tuned.json``.

    The entry has the fields of :func:`prr_experiments.cli.tune.record` (``objective`` is
    ``mean normalized <metric>``; ``metrics`` holds the largest magnitude over the conditions
    of each signed maximum and the peak torque over every condition and replicate) and:
    ``conditions``, ``reference``, ``normalization``, ``normalized_errors`` (per condition),
    ``sampler_seed``, and ``edges`` (the gains at an edge of their search range).
    """
    path = Path(report_dir) / "tuned.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    attrs = study.user_attrs
    controller = attrs["controller"]
    data[controller] = {
        "study": study.study_name,
        "trials": len(study.trials),
        "objective": f"mean normalized {attrs['objective']}",
        "value": best.value,
        "torque_limit_Nm": attrs["torque_limit_Nm"],
        "overrides": [conditions_text(attrs["conditions"], attrs["label"])],
        "gains": best.params,
        "metrics": {key: best.user_attrs[key] for key in (*SIGNED_MAXIMA, "torque_max_Nm")},
        "conditions": attrs["conditions"],
        "reference": attrs["reference"],
        "normalization": attrs["normalization"],
        "normalized_errors": best.user_attrs["normalized_errors"],
        "sampler_seed": attrs["sampler_seed"],
        "edges": edges(controller, best.params),
    }
    return write_json(path, data)
