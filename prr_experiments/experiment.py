"""Run one experiment from a config: the plain function behind ``prr-run``.

>>> from prr_experiments.experiment import load_config, run_experiment
>>> outcome = run_experiment(load_config(["controller=pd"]))  # doctest: +SKIP
>>> outcome.metrics["x_err_max_mm"]  # doctest: +SKIP
"""

from __future__ import annotations

import functools
from dataclasses import dataclass, field, replace

from omegaconf import DictConfig, OmegaConf

from prr_experiments.config.build import (
    ConfigError,
    ControllerInputs,
    build_controller,
    build_effects,
    build_mismatch,
    build_payload,
    build_population,
    build_robot,
    build_sim,
    build_trajectory,
    check_config,
    check_group,
)
from prr_experiments.config.checks import plain, shown
from prr_experiments.config.schema import defaults_of
from prr_experiments.control import Controller
from prr_experiments.control.coupling import coupling_parts
from prr_experiments.control.decomposition import (
    applied_gain_metrics,
    decomposition_metrics,
    feedback_parts,
)
from prr_experiments.control.model_error import controller_model
from prr_experiments.metrics import coupling_metrics, replicate_summary, run_metrics
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import (
    PayloadSettings,
    RunSetup,
    RunSetupError,
    SimSettings,
    SimulationResult,
    execute,
    execute_replicates,
    prepare_run,
)
from prr_experiments.sim.setup import reference_samples, sample_times, with_controller

#: Reference sampling rate (Hz) for scaling the estimator's P(0) by regressor column RMS.
SCALING_RATE = 2_000.0


@dataclass(frozen=True)
class BuiltExperiment:
    """Everything one run needs, built and checked (``setup`` is ready to execute)."""

    robot: PRRRobot
    trajectory: object
    controller: Controller
    settings: SimSettings
    payload: PayloadSettings
    setup: RunSetup
    #: What each replicate's controller was built from (one, or one per replicate for a
    #: random model error): :func:`with_controller_of` builds another controller from them.
    controller_inputs: tuple[ControllerInputs, ...] = ()


@dataclass
class ExperimentOutcome:
    """A run's result (replicate 0), its metrics (over the replicates, when there are several)
    and what it was built from; ``replicates`` and ``replicate_metrics`` hold every replicate
    (empty for a single run)."""

    result: SimulationResult
    metrics: dict
    built: BuiltExperiment
    replicates: list[SimulationResult] = field(default_factory=list)
    replicate_metrics: list[dict] = field(default_factory=list)


def build_experiment(cfg: DictConfig) -> BuiltExperiment:
    """Build and check everything (raises :class:`ConfigError` before any simulation)."""
    check_config(cfg)
    robot = build_robot(cfg.robot)
    payload = build_payload(cfg.payload)
    trajectory = build_trajectory(cfg.trajectory)
    settings = build_sim(cfg.sim)
    effects = build_effects(cfg)
    duration = settings.run_duration(trajectory)
    true_theta = robot.parameters.with_payload(payload.mass, payload.inertia).theta()
    # The reference to scale an estimator's P(0) by, made once if a controller asks.
    scaling = functools.cache(
        lambda: reference_samples(
            trajectory, sample_times(duration, min(SCALING_RATE, settings.control_rate))
        )
    )
    error = build_mismatch(cfg.mismatch)
    # A random model error is drawn per replicate: each replicate has its own controller.
    inputs = []
    first = settings.first_replicate
    for replicate in range(first, first + (settings.replicates if error.random else 1)):
        try:
            model, theta_nominal = controller_model(robot, error, replicate)
        except ValueError as problem:
            raise ConfigError(
                f"mismatch {cfg.mismatch.name!r} is not allowed: the controller's model is not "
                f"a robot ({problem})"
            ) from problem
        inputs.append(
            ControllerInputs(
                model,
                settings.control_rate,
                cfg.estimator,
                scaling,
                true_theta,
                settings.torque_limit,
                theta_nominal,
            )
        )
    controllers = [build_controller(cfg.controller, one) for one in inputs]
    controller = controllers[0]
    try:
        setup = prepare_run(
            robot,
            controllers,
            trajectory,
            settings,
            payload,
            effects,
            build_population(cfg.population),
        )
    except RunSetupError as error:
        if error.key == "trajectory":
            raise ConfigError(_unusable_trajectory(cfg, error)) from error
        raise ConfigError(str(error)) from error
    return BuiltExperiment(robot, trajectory, controller, settings, payload, setup, tuple(inputs))


def with_controller_of(built: BuiltExperiment, controller: DictConfig) -> BuiltExperiment:
    """``built`` with its controller built again from ``controller`` (a config's
    ``controller`` node): what :func:`build_experiment` gives for a config that is
    ``built``'s with values of controller keys changed (``prr-tune``'s trials: the same
    condition, other gains), in a fraction of its time. Only the controller's keys are checked
    again: gains do not change which of the other groups' keys apply.

    Raises
    ------
    ConfigError
        If the controller's keys are bad input.
    """
    check_group(controller, "controller")
    controllers = [build_controller(controller, one) for one in built.controller_inputs]
    try:
        setup = with_controller(built.setup, controllers)
    except RunSetupError as error:
        raise ConfigError(str(error)) from error
    return replace(built, controller=controllers[0], setup=setup)


def _changed_keys(cfg: DictConfig, group: str) -> list[str]:
    """``key = value`` of the keys of ``group`` that differ from their schema's defaults."""
    node = cfg[group]
    defaults = defaults_of(OmegaConf.get_type(node))
    changed = []
    for key in node:
        value = plain(node[key])
        default = defaults.get(key)
        default = list(default) if isinstance(default, tuple) else default
        if key != "name" and not isinstance(value, dict) and value != default:
            changed.append(f"{group}.{key} = {shown(value)}")
    return changed


def _unusable_trajectory(cfg: DictConfig, error: Exception) -> str:
    """The reference leaves the usable workspace: name the settings that put it there."""
    changed = _changed_keys(cfg, "trajectory") + _changed_keys(cfg, "robot")
    cause = f" (set: {'; '.join(changed)})" if changed else ""
    return (
        f"trajectory {cfg.trajectory.name!r} is not allowed with this robot{cause}: {error}; "
        "allowed: a reference that stays in the robot's workspace, off its singularities and "
        "inside its strokes"
    )


def _measured(controller: Controller, result: SimulationResult, references) -> dict:
    """:func:`run_metrics` plus, for a completed run, the coupling's share of its feedback
    force (:mod:`prr_experiments.control.coupling`) and, for the printed adaptive law, the RMS
    of its feedback's parts (:mod:`prr_experiments.control.decomposition`)."""
    metrics = run_metrics(result)
    if result.ok:
        parts = feedback_parts(controller, result, references)
        if parts is not None:
            metrics.update(decomposition_metrics(parts))
        split = coupling_parts(controller, result, references, parts)
        if split is not None:
            metrics.update(coupling_metrics(split.feedback, split.coupling))
    return metrics


def run_experiment(cfg: DictConfig) -> ExperimentOutcome:
    """Build, simulate and measure one experiment. Simulation failures are a run status.

    The metrics end with the gains the controller applied (``applied_*``: for
    ``adaptive_matched`` the derived ones).
    """
    built = build_experiment(cfg)
    references = built.setup.reference_array
    gains = applied_gain_metrics(built.controller)
    if built.settings.replicates == 1:
        result = execute(built.setup)
        metrics = _measured(built.controller, result, references)
        (replicate,) = built.setup.replicates
        if replicate.draw is not None or replicate.index:
            # Which robot and seeds, for a run of one replicate of a study.
            metrics = {**replicate.columns(), **metrics}
        return ExperimentOutcome(result, {**metrics, **gains}, built)
    results = execute_replicates(built.setup)
    per_replicate = []
    for replicate, result in zip(built.setup.replicates, results, strict=True):
        measured = _measured(replicate.controller, result, references)
        row = {**replicate.columns(), **measured}
        if cfg.mismatch.get("random"):
            row["mismatch_seed"] = int(cfg.mismatch.seed) + replicate.index
        per_replicate.append(row)
    metrics = replicate_summary(per_replicate)
    return ExperimentOutcome(results[0], {**metrics, **gains}, built, results, per_replicate)


def load_config(
    overrides: list[str] | None = None,
    config_dir: str | None = None,
    return_hydra_config: bool = False,
) -> DictConfig:
    """Compose the config as ``prr-run`` would, for notebooks (Hydra's compose API)."""
    from hydra import compose, initialize_config_dir, initialize_config_module

    from prr_experiments.config.schema import register_configs

    register_configs()
    if config_dir is None:
        with initialize_config_module("prr_experiments.conf", version_base="1.3"):
            return compose("config", list(overrides or []), return_hydra_config)
    with initialize_config_dir(config_dir, version_base="1.3"):
        return compose("config", list(overrides or []), return_hydra_config)
