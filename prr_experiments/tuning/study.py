"""The Optuna study of ``prr-tune``: what is tuned (:class:`TuningSpec`), the study that keeps
it in its storage, its trials, and the best feasible trial.

A study tunes one controller on one condition or several. With a reference controller (the
``--experiment`` and ``--condition`` modes) each condition's error is divided by the
reference's on the same condition and seeds; the reference errors (the denominators) are
simulated once, when the study is created, and kept in the study's storage with the
conditions. Without one (a single condition given as overrides) the metric itself is
minimized. Resuming a study reuses its stored settings, and resuming it with other
conditions, another controller, objective, torque limit or reference is refused. The first
trial of a new study is the controller's documented default gains, so the best can only
improve on them. Each controller gets the budget and the sampler seed it is given
(``prr-tune`` gives every controller the same ``--trials`` and ``--seed``; both recorded).
What a dashboard shows beyond the spec (the search ranges, the stability cap) is
:mod:`.dashboard`'s.
"""

from __future__ import annotations

import hashlib
import json
import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass

import optuna

from prr_experiments.experiment import load_config
from prr_experiments.io import storage_lock
from prr_experiments.metrics import objective_names
from prr_experiments.sim.interrupts import only_at_safe_points
from prr_experiments.tuning.composition import ComposedCondition, compose_conditions
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.dashboard import DASHBOARD_ATTRIBUTES, dashboard_attributes
from prr_experiments.tuning.objective import TrialObjective, torque_excess, trial_outcome
from prr_experiments.tuning.record import TunedResult
from prr_experiments.tuning.runs import SIGNED_MAXIMA, reference_errors
from prr_experiments.tuning.sampling import reseed
from prr_experiments.tuning.search_spaces import SEARCH_SPACES, edges

#: The reference controller's overrides of the multi-condition modes, unless another is
#: given: PD at its documented gains (no estimator, no adaptation: the same denominator
#: whatever is tuned).
DEFAULT_REFERENCE = ("controller=pd",)
NORMALIZATION = (
    "mean over conditions of the mean over replicates of |{objective}| divided by the "
    "reference controller's ({reference}) on the same condition and seeds"
)
#: The label of conditions given as override sets (not a preset).
OVERRIDE_SETS = "conditions"
#: Study attributes that must not change when a study is resumed.
FIXED_ATTRIBUTES = ("controller", "conditions", "reference", "objective", "torque_limit_Nm")


@dataclass(frozen=True)
class TuningSpec:
    """What a study tunes.

    Parameters
    ----------
    controller : str
        A key of :data:`~prr_experiments.tuning.search_spaces.SEARCH_SPACES`.
    conditions : list of list of str
        The tuned conditions as overrides (:mod:`prr_experiments.tuning.conditions`); one
        condition is a one-element list.
    objective : str
        The metric minimized (a key of :func:`~prr_experiments.metrics.run_metrics`).
    torque_limit : float
        Peak motor torque allowed on every condition and replicate (N*m).
    reference : list of str or None
        The reference controller's overrides that normalize each condition; None: the
        metric itself (mean over conditions and replicates of its magnitude).
    label : str
        What the conditions are called (the preset's name) in the study's name and record.
    """

    controller: str
    conditions: list[list[str]]
    objective: str = "position_err_rms_mm"
    torque_limit: float = math.inf
    reference: list[str] | None = None
    label: str = OVERRIDE_SETS

    def __post_init__(self):
        # Lists, as they come back from the study's JSON storage, so that they compare equal.
        object.__setattr__(self, "conditions", [list(c) for c in self.conditions])
        if self.reference is not None:
            object.__setattr__(self, "reference", list(self.reference))

    def fixed(self) -> dict:
        """The values of :data:`FIXED_ATTRIBUTES`, as the study stores them."""
        values = (self.controller, self.conditions, self.reference, self.objective)
        return dict(zip(FIXED_ATTRIBUTES, (*values, self.torque_limit), strict=True))

    @property
    def one_condition(self) -> bool:
        """Whether this is the single-condition mode: one condition, not normalized."""
        return self.reference is None and len(self.conditions) == 1


def check_spec(spec: TuningSpec) -> None:
    """Refuse a spec that cannot be tuned (before anything is composed or simulated).

    Raises
    ------
    ConditionError
        If the controller or the objective is not allowed or there is no condition.
    """
    if spec.controller not in SEARCH_SPACES:
        raise ConditionError(
            f"controller = {spec.controller!r} is not allowed; allowed: {list(SEARCH_SPACES)}"
        )
    if spec.objective not in objective_names():
        raise ConditionError(
            f"objective = {spec.objective!r} is not allowed; allowed: {objective_names()}"
        )
    if not spec.conditions:
        raise ConditionError("no training condition: at least one")


def study_name(spec: TuningSpec) -> str:
    """The default study name: the settings for one condition; with several, a digest of the
    conditions and the reference, so that another set of conditions starts a new study."""
    head = f"{spec.controller}-{spec.objective}-{spec.torque_limit:g}Nm-"
    if spec.one_condition:
        return head + "-".join(spec.conditions[0])
    digest = hashlib.sha1(json.dumps([spec.conditions, spec.reference]).encode()).hexdigest()
    return f"{head}{spec.label}-{digest[:10]}"


def spec_of(study: optuna.Study) -> TuningSpec:
    """The spec a study was created with (its stored attributes)."""
    attrs = study.user_attrs
    # Single-condition studies made before the two modes were one kept only their overrides.
    conditions = attrs.get("conditions", [attrs.get("overrides", [])])
    return TuningSpec(
        attrs["controller"],
        conditions,
        attrs["objective"],
        attrs["torque_limit_Nm"],
        attrs.get("reference"),
        attrs.get("label", OVERRIDE_SETS),
    )


def _initialize(study: optuna.Study, spec: TuningSpec, seed: int) -> None:
    """Store ``spec`` (and the reference errors, simulated now) in a new study."""
    references = None
    if spec.reference is not None:
        references = reference_errors(spec.conditions, spec.reference, spec.objective)
    for key, value in spec.fixed().items():
        study.set_user_attr(key, value)
    study.set_user_attr("label", spec.label)
    study.set_user_attr("sampler_seed", seed)
    if references is not None:
        study.set_user_attr("reference_errors", references)
        wording = NORMALIZATION.format(objective=spec.objective, reference=" ".join(spec.reference))
        study.set_user_attr("normalization", wording)


def _check_resumed(study: optuna.Study, spec: TuningSpec) -> None:
    stored, wanted = spec_of(study).fixed(), spec.fixed()
    for key in FIXED_ATTRIBUTES:
        if stored[key] != wanted[key]:
            raise ConditionError(
                f"study {study.study_name!r} was created with {key} = {stored[key]!r}, not "
                f"{wanted[key]!r}: resume it with the same settings, or give another --study"
            )


def open_study(
    spec: TuningSpec, storage: str, name: str | None = None, seed: int = 0
) -> tuple[optuna.Study, TrialObjective]:
    """Create the study of ``spec`` in ``storage``, or load it to resume it, and its objective.

    Every condition is composed (and built once) first, so bad input is refused before
    anything is simulated; then a new study simulates its reference errors.

    Parameters
    ----------
    spec : TuningSpec
        What is tuned.
    storage : str
        Optuna storage URL (``sqlite:///...``).
    name : str or None
        Study name; None: :func:`study_name`.
    seed : int
        The study's sampler seed (a resumed session draws from its own stream,
        :func:`~prr_experiments.tuning.sampling.reseed`).

    Returns
    -------
    (optuna.Study, TrialObjective)
        The study, and the objective of its trials on the conditions composed here.

    Raises
    ------
    ConditionError
        If the spec or a condition is not allowed, the reference cannot normalize a
        condition, or a resumed study was created with other settings.
    """
    check_spec(spec)
    conditions = compose_conditions(spec.controller, spec.conditions)
    # One process at a time creates the database and the study and queues the defaults (two
    # prr-tune at once on one SQLite file both wrote its schema, or both queued the defaults).
    with storage_lock(storage):
        study = optuna.create_study(
            study_name=name or study_name(spec),
            storage=storage,
            direction="minimize",
            load_if_exists=True,
        )
        reseed(study, seed)
        if "controller" in study.user_attrs:
            _check_resumed(study, spec)
        else:
            _initialize(study, spec, seed)
        defaults = load_config([f"controller={spec.controller}"]).controller
        gains = {key: float(defaults[key]) for key in SEARCH_SPACES[spec.controller]}
        _describe(study, spec, conditions, gains)
        states = optuna.trial.TrialState
        started = (states.COMPLETE, states.WAITING, states.RUNNING)
        if not any(trial.state in started for trial in study.trials):
            study.enqueue_trial(gains)
    return study, _objective(spec, conditions, study)


def _describe(
    study: optuna.Study,
    spec: TuningSpec,
    conditions: list[ComposedCondition],
    default_gains: dict[str, float],
) -> None:
    """Store what a dashboard shows beside the spec (:mod:`.dashboard`) and the name of the
    minimized value, unless the study has them (a study made before them gets them now)."""
    if not all(key in study.user_attrs for key in DASHBOARD_ATTRIBUTES):
        bounds = [condition.bound for condition in conditions]
        for key, value in dashboard_attributes(spec.controller, bounds, default_gains).items():
            study.set_user_attr(key, value)
    if study.metric_names is None:
        normalized = spec.reference is not None
        name = f"mean normalized {spec.objective}" if normalized else spec.objective
        # Optuna marks metric names experimental (since 3.2); the warning says nothing to a user.
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            study.set_metric_names([name])


def _objective(
    spec: TuningSpec, conditions: list[ComposedCondition], study: optuna.Study
) -> TrialObjective:
    references = study.user_attrs.get("reference_errors")
    return TrialObjective(
        spec.controller, conditions, references, spec.objective, spec.torque_limit
    )


def make_objective(study: optuna.Study) -> TrialObjective:
    """The objective of the trials of a study :func:`open_study` created (a worker's), its
    conditions composed here from the study's stored spec.

    Raises
    ------
    ConditionError
        If a condition is bad input (before any trial runs).
    """
    spec = spec_of(study)
    return _objective(spec, compose_conditions(spec.controller, spec.conditions), study)


def tune(
    spec: TuningSpec,
    trials: int,
    storage: str,
    name: str | None = None,
    seed: int = 0,
    progress_bar: bool = False,
) -> optuna.Study:
    """Run (or resume) the study of ``spec`` for ``trials`` more trials and return it
    (:func:`open_study`); ``progress_bar`` shows Optuna's bar (trials done, time elapsed and
    left) on stderr."""
    study, objective = open_study(spec, storage, name, seed)
    # A Ctrl-C lands in the objective (a failed trial), never in Optuna's own bookkeeping.
    with only_at_safe_points():
        study.optimize(objective, n_trials=trials, show_progress_bar=progress_bar)
    return study


def run_worker(study_name: str, storage: str, trials: int, seed: int) -> int:
    """One worker of a study that several processes share through its storage.

    Parameters
    ----------
    study_name, storage : str
        The study :func:`open_study` created.
    trials : int
        Trials this worker runs.
    seed : int
        The worker's own sampler seed (workers with one seed would propose the same gains).

    Returns
    -------
    int
        The number of trials in the study when this worker finished.
    """
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(
        study_name=study_name, storage=storage, sampler=optuna.samplers.TPESampler(seed=seed)
    )
    with only_at_safe_points():
        study.optimize(make_objective(study), n_trials=trials)
    return len(study.trials)


def best_feasible(study: optuna.Study) -> optuna.trial.FrozenTrial | None:
    """The completed trial of smallest objective within the torque limit, None if none is."""
    feasible = [
        trial
        for trial in study.trials
        if trial.state == optuna.trial.TrialState.COMPLETE and torque_excess(trial) <= 0
    ]
    return min(feasible, key=lambda trial: trial.value) if feasible else None


def conditions_text(conditions: Sequence[Sequence[str]], label: str) -> str:
    """The conditions in one line: the preset's name, or each override set."""
    if label != OVERRIDE_SETS:
        return f"{len(conditions)} conditions of experiment={label}"
    return f"{len(conditions)} conditions: " + " | ".join(
        " ".join(c) or "defaults" for c in conditions
    )


def tuned_result(study: optuna.Study, best: optuna.trial.FrozenTrial) -> TunedResult:
    """The ``tuned.json`` record of ``study``'s trial ``best`` (:func:`best_feasible`)."""
    spec = spec_of(study)
    gains = {gain: best.params[gain] for gain in SEARCH_SPACES[spec.controller]}
    normalized = spec.reference is not None
    outcome = trial_outcome(best)
    return TunedResult(
        study=study.study_name,
        trials=len(study.trials),
        objective=f"mean normalized {spec.objective}" if normalized else spec.objective,
        value=best.value,
        torque_limit_Nm=spec.torque_limit,
        overrides=(
            spec.conditions[0]
            if spec.one_condition
            else [conditions_text(spec.conditions, spec.label)]
        ),
        gains=gains,
        metrics={key: outcome[key] for key in (*SIGNED_MAXIMA, "torque_max_Nm")},
        conditions=spec.conditions,
        reference=spec.reference,
        normalization=study.user_attrs.get("normalization"),
        normalized_errors=outcome["normalized_errors"] if normalized else None,
        sampler_seed=study.user_attrs.get("sampler_seed"),
        edges=edges(spec.controller, gains),
    )
