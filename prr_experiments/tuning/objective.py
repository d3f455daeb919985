"""The Optuna objective of ``prr-tune``, one for one condition or many.

A trial proposes the controller's gains with the sampled-data cap of every condition
(:func:`propose_gains`), runs the controller with them on each condition in turn (the
condition's run with the controller built again with the gains set,
:func:`.runs.run_trial`), and scores the mean
over conditions of each condition's mean over replicates of ``|error|``, divided by the
reference controller's error on the same condition and seeds when the study has a reference
(:mod:`.normalization`). The torque excess over every condition and replicate is the
constraint (feasible when <= 0). One condition that fails (diverges, is not a valid config)
fails the trial with :data:`PENALTY`; the conditions after it are not run.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import optuna

from prr_experiments.sim.interrupts import raise_if_interrupted
from prr_experiments.tuning.composition import ComposedCondition
from prr_experiments.tuning.normalization import mean_normalized_error, normalized_errors
from prr_experiments.tuning.runs import (
    SIGNED_MAXIMA,
    ConditionResult,
    largest_magnitude,
    run_trial,
)
from prr_experiments.tuning.sampled_cap import ConditionBound, suggest_gains

#: The objective and the torque excess (N*m) of a failed trial: worse than any completed one.
PENALTY = 1e6
#: The user attribute that holds what a trial measured: ``status`` (and ``reason`` when it
#: failed), and when it completed ``torque_max_Nm``, the signed maxima (largest magnitude over
#: every condition and replicate), ``errors`` (per condition and replicate) and, normalized,
#: ``normalized_errors`` (per condition).
OUTCOME = "outcome"
#: The trial's constraint: peak motor torque over every condition and replicate minus the
#: limit (N*m).
TORQUE_EXCESS = "torque_excess_Nm"


def propose_gains(
    trial: optuna.Trial, controller: str, bounds: Sequence[ConditionBound]
) -> dict[str, float]:
    """The trial's gains: log-uniform in the controller's ranges, each capped so that the
    loop stays within the tuning margin of its sampled-data limit on every condition's
    ``bounds`` (:func:`~prr_experiments.tuning.sampled_cap.suggest_gains`)."""
    return suggest_gains(
        controller,
        lambda name, low, high: trial.suggest_float(name, low, high, log=True),
        bounds,
    )


class TrialObjective:
    """The objective ``study.optimize`` calls, on conditions composed once for the study.

    Parameters
    ----------
    controller : str
        The tuned controller (a key of
        :data:`~prr_experiments.tuning.search_spaces.SEARCH_SPACES`).
    conditions : sequence of ComposedCondition
        The tuned conditions (:func:`~prr_experiments.tuning.composition.compose_conditions`).
    references : list of list of float, or None
        The reference controller's error per condition and replicate; None: not normalized.
    objective : str
        The metric (a key of :func:`~prr_experiments.metrics.run_metrics`).
    torque_limit : float
        Peak motor torque allowed on every condition and replicate (N*m).

    Attributes
    ----------
    simulation_s : dict of int to float
        Per trial number, the wall time its simulations took (s): the rest of the trial's
        time is the tuner's overhead (:mod:`.overhead`).
    """

    def __init__(
        self,
        controller: str,
        conditions: Sequence[ComposedCondition],
        references: list[list[float]] | None,
        objective: str,
        torque_limit: float,
    ):
        self.controller = controller
        self.conditions = list(conditions)
        self.bounds = [condition.bound for condition in self.conditions]
        self.references = references
        self.objective = objective
        self.torque_limit = torque_limit
        self.simulation_s: dict[int, float] = {}

    def __call__(self, trial: optuna.Trial) -> float:
        raise_if_interrupted()  # a Ctrl-C that a storage callback dropped ends it here
        gains = propose_gains(trial, self.controller, self.bounds)
        results: list[ConditionResult] = []
        self.simulation_s[trial.number] = 0.0
        for condition in self.conditions:
            result = run_trial(condition, gains, self.objective)
            self.simulation_s[trial.number] += result.simulation_s
            if result.status != "completed":
                return _failed(trial, condition, result)
            results.append(result)
        return self._scored(trial, results)

    def _scored(self, trial: optuna.Trial, results: list[ConditionResult]) -> float:
        errors = [result.errors for result in results]
        torque = max(result.torque_max_Nm for result in results)
        outcome = {"status": "completed", "torque_max_Nm": torque, "errors": errors}
        if self.references is not None:
            outcome["normalized_errors"] = normalized_errors(errors, self.references).tolist()
        for key in SIGNED_MAXIMA:
            outcome[key] = largest_magnitude([result.maxima[key] for result in results])
        _record(trial, outcome, torque - self.torque_limit)
        return mean_normalized_error(errors, self.references)


def _record(trial: optuna.Trial, outcome: dict, excess: float) -> None:
    """Store the trial's :data:`OUTCOME` and its torque excess (the constraint): two writes,
    as each write is a transaction of the storage (tens of ms on a busy disk)."""
    trial.set_user_attr(OUTCOME, outcome)
    trial.set_constraint(TORQUE_EXCESS, excess)


def _failed(trial: optuna.Trial, condition: ComposedCondition, result: ConditionResult) -> float:
    """Record why the trial failed on ``condition`` and return :data:`PENALTY`."""
    reason = f"condition {condition.label}: {result.reason}"
    _record(trial, {"status": result.status, "reason": reason}, PENALTY)
    return PENALTY


def trial_outcome(trial: optuna.trial.FrozenTrial) -> dict:
    """What :class:`TrialObjective` recorded of a trial (:data:`OUTCOME`)."""
    # Trials of studies made before the outcome was one attribute have each key on its own.
    return trial.user_attrs.get(OUTCOME, trial.user_attrs)


def torque_excess(trial: optuna.trial.FrozenTrial) -> float:
    """The trial's peak torque over the limit (N*m; feasible when <= 0), inf if not set."""
    return trial.constraints.get(TORQUE_EXCESS, math.inf)
