"""The training conditions of a multi-condition tuning: override sets, as ``prr-run
--multirun`` would make them.

An experiment preset lists its conditions in ``hydra.sweeper.params``; each comma list is
swept and the jobs are their Cartesian product, exactly as Hydra's basic sweeper does it (its
own ``split_arguments``), with overrides typed after the preset replacing its values of the
same key. A condition is the plant, the move, the sensing and the run's settings: the
controller is not part of it (the tuned one, or the reference, is added when it runs), so the
preset's ``controller`` sweep is dropped and a condition may not set ``controller.*`` keys.
"""

from __future__ import annotations

import importlib.resources
import shlex
from collections.abc import Sequence

from hydra._internal.core_plugins.basic_sweeper import BasicSweeper
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.errors import HydraException
from omegaconf import OmegaConf

from prr_experiments.experiment import load_config

#: The config group a condition does not choose.
CONTROLLER = "controller"


class ConditionError(ValueError):
    """The training conditions cannot be built (the message names the input and why)."""


def shipped_presets() -> list[str]:
    """The options of the ``experiment`` group shipped with the package."""
    folder = importlib.resources.files("prr_experiments.conf") / "experiment"
    return sorted(
        p.name.removesuffix(".yaml") for p in folder.iterdir() if p.name.endswith(".yaml")
    )


def _key(override) -> str:
    return override.key_or_group


def sweep_jobs(arguments: Sequence[str]) -> list[list[str]]:
    """The override lists of the jobs that ``prr-run --multirun <arguments>`` would run.

    Parameters
    ----------
    arguments : sequence of str
        Hydra overrides; comma lists and ``range(...)`` are sweeps.

    Returns
    -------
    list of list of str
        One override list per job, in Hydra's job order.

    Raises
    ------
    ConditionError
        If an override cannot be parsed or its sweep is not a discrete one.
    """
    try:
        overrides = OverridesParser.create().parse_overrides(list(arguments))
        return [list(job) for job in BasicSweeper.split_arguments(overrides, None)[0]]
    except HydraException as error:
        raise ConditionError(f"the overrides {list(arguments)} are not allowed: {error}") from error


def _without_controller(jobs: list[list[str]], source: str) -> list[list[str]]:
    """The jobs with the ``controller`` choice dropped, refused if they set controller keys,
    duplicates removed (a preset sweeping the controller repeats each condition)."""
    parser = OverridesParser.create()
    conditions: list[list[str]] = []
    for job in jobs:
        kept = []
        for text, override in zip(job, parser.parse_overrides(job), strict=True):
            key = _key(override)
            if key == CONTROLLER:
                continue
            if key.startswith(f"{CONTROLLER}."):
                raise ConditionError(
                    f"{source}: {text} is not allowed in a training condition: the gains are "
                    "what is tuned, and the controller is chosen by --controller (a condition "
                    "sets the plant, the move, the sensing and the run)"
                )
            kept.append(text)
        if kept not in conditions:
            conditions.append(kept)
    return conditions


def preset_conditions(experiment: str, overrides: Sequence[str] = ()) -> list[list[str]]:
    """The training conditions of the experiment preset ``experiment``.

    Parameters
    ----------
    experiment : str
        An option of the ``experiment`` config group (``conf/experiment/<name>.yaml``).
    overrides : sequence of str
        Overrides for every condition (as typed after the preset on ``prr-run``'s command
        line; they replace the preset's sweep of the same key).

    Returns
    -------
    list of list of str
        One override list per condition, each starting with ``experiment=<name>``.

    Raises
    ------
    ConditionError
        If the preset does not exist, sweeps nothing, or a condition sets a controller key.
    """
    arguments = [f"experiment={experiment}", *overrides]
    try:
        config = load_config(arguments, return_hydra_config=True)
    except HydraException as error:
        first_line = str(error).splitlines()[0]
        raise ConditionError(
            f"experiment = {experiment!r} is not allowed ({first_line}); allowed: "
            f"{shipped_presets()}"
        ) from error
    params = config.hydra.sweeper.params
    params = OmegaConf.to_container(params) if params is not None else {}
    if not params:
        raise ConditionError(
            f"experiment = {experiment!r} is not allowed: it lists no conditions "
            "(hydra.sweeper.params is empty); allowed: a preset whose hydra.sweeper.params "
            "sweeps the training conditions"
        )
    jobs = sweep_jobs([*(f"{key}={value}" for key, value in params.items()), *arguments])
    return _without_controller(jobs, f"experiment {experiment!r}")


def override_conditions(
    conditions: Sequence[str], overrides: Sequence[str] = ()
) -> list[list[str]]:
    """The training conditions given as override sets (``--condition "<overrides>"``).

    Parameters
    ----------
    conditions : sequence of str
        One string of space-separated overrides per condition (shell quoting allowed); a comma
        list in one makes several conditions, as in ``prr-run --multirun``.
    overrides : sequence of str
        Overrides for every condition, replacing a condition's value of the same key.

    Returns
    -------
    list of list of str
        One override list per condition.

    Raises
    ------
    ConditionError
        If there is no condition, one sets a controller key, or one cannot be parsed.
    """
    if not conditions:
        raise ConditionError("no condition given: at least one --condition")
    expanded: list[list[str]] = []
    for text in conditions:
        for condition in _without_controller(
            sweep_jobs([*shlex.split(text), *overrides]), f"--condition {text!r}"
        ):
            if condition not in expanded:
                expanded.append(condition)
    return expanded
