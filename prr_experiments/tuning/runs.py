"""One controller on one tuned condition: its replicates' objective errors, peak torque and
signed maxima, and the time its simulations took.

A trial needs these few numbers of every replicate, not a ``prr-run`` job's whole record:
:func:`run_condition` builds and simulates exactly as
:func:`~prr_experiments.experiment.run_experiment` does and measures each replicate with the
same parts of :func:`~prr_experiments.metrics.run_metrics` (so the errors are the ones
``prr-run`` writes), but skips what only a job's files use (the metrics the trial does not
read, the feedback decomposition, the bootstrap intervals of the replicate summary), which
cost more than the simulations of a trial.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass, field

from omegaconf import DictConfig

from prr_experiments.config.build import ConfigError
from prr_experiments.experiment import BuiltExperiment, build_experiment, with_controller_of
from prr_experiments.metrics import joint_metrics, pose_metrics, run_status, torque_metrics
from prr_experiments.sim import execute, execute_replicates
from prr_experiments.tuning.composition import ComposedCondition, compose, condition_label
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.normalization import check_references

#: The signed maxima recorded with the best trial (mm, mm, deg).
SIGNED_MAXIMA = ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg")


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
        The objective metric of each replicate, in replicate order (empty unless completed).
    torque_max_Nm : float
        The peak motor torque over every replicate (N*m; inf unless completed).
    maxima : dict of str to float
        Each of :data:`SIGNED_MAXIMA`, the largest magnitude over the replicates with its sign.
    simulation_s : float
        Wall time of the simulations themselves (s): what a trial cannot do without.
    """

    status: str
    reason: str
    errors: list[float] = field(default_factory=list)
    torque_max_Nm: float = math.inf
    maxima: dict[str, float] = field(default_factory=dict)
    simulation_s: float = 0.0


def largest_magnitude(values: Sequence[float]) -> float:
    """The value of largest magnitude, with its sign."""
    return max(values, key=abs)


def trial_metrics(result, objective: str) -> dict[str, float | str | bool]:
    """What a trial reads of one replicate: :func:`~prr_experiments.metrics.run_status`, the
    pose and torque metrics (the signed maxima, the peak torque), and the rest of
    :func:`~prr_experiments.metrics.run_metrics` only when ``objective`` is there; each value
    the one ``run_metrics`` gives (they are its parts)."""
    metrics = run_status(result)
    if result.time.size == 0:
        return metrics
    metrics.update(pose_metrics(result))
    metrics.update(torque_metrics(result))
    if objective not in metrics:
        metrics.update(joint_metrics(result))
    return metrics


def run_condition(config: DictConfig, objective: str) -> ConditionResult:
    """Build, simulate and measure the run ``config`` composes (every replicate).

    Parameters
    ----------
    config : omegaconf.DictConfig
        A composed config.
    objective : str
        The metric read from each replicate (a key of
        :func:`~prr_experiments.metrics.run_metrics`).

    Returns
    -------
    ConditionResult
        A bad config is status ``invalid_config`` with the checks' message as the reason.
    """
    try:
        built = build_experiment(config)
    except ConfigError as error:
        return ConditionResult("invalid_config", str(error))
    return _measured(built, objective)


def run_trial(
    condition: ComposedCondition, gains: dict[str, float], objective: str
) -> ConditionResult:
    """:func:`run_condition` of the condition composed with ``controller.<gain>=<value>``
    overrides, the same numbers, with only the controller built again from the condition's
    run built once (:func:`~prr_experiments.experiment.with_controller_of`)."""
    try:
        built = with_controller_of(condition.built, condition.controller_with_gains(gains))
    except ConfigError as error:
        return ConditionResult("invalid_config", str(error))
    return _measured(built, objective)


def _measured(built: BuiltExperiment, objective: str) -> ConditionResult:
    """Simulate every replicate of ``built`` and measure what a trial reads."""
    start = time.perf_counter()
    if built.settings.replicates == 1:
        results = [execute(built.setup)]
    else:
        results = execute_replicates(built.setup)
    simulation_s = time.perf_counter() - start
    rows = [trial_metrics(result, objective) for result in results]
    for replicate, row in enumerate(rows):
        if row["status"] != "completed":
            where = f"replicate {replicate} of {len(rows)}: " if len(rows) > 1 else ""
            return ConditionResult(row["status"], where + row["reason"], simulation_s=simulation_s)
    return ConditionResult(
        "completed",
        "",
        [float(row[objective]) for row in rows],
        max(float(row["torque_max_Nm"]) for row in rows),
        {key: largest_magnitude([float(row[key]) for row in rows]) for key in SIGNED_MAXIMA},
        simulation_s,
    )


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
    labels = [condition_label(index, condition) for index, condition in enumerate(conditions)]
    for label, condition in zip(labels, conditions, strict=True):
        result = run_condition(compose([*condition, *reference], label), objective)
        if result.status == "invalid_config":
            raise ConditionError(f"condition {label} is not allowed: {result.reason}")
        if result.status != "completed":
            raise ConditionError(
                f"the reference ({' '.join(reference)}) {result.status} on condition {label}: "
                f"{result.reason}; it cannot normalize that condition (choose another "
                "--reference, or leave the condition out)"
            )
        errors.append(result.errors)
    try:
        check_references(errors, labels)
    except ValueError as error:
        raise ConditionError(str(error)) from error
    return errors
