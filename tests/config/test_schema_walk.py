"""Every key of every option's schema, tried with values a user could type by mistake.

Each case goes the way ``prr-run`` takes it (the up-front check of the overrides, Hydra's
composition, the builders, the simulation) and must end in one of two ways: refused with a
message that names the key and says what is allowed (``prr-run`` exits 2), or a run whose
status is ``completed`` or a failure with its reason, with the value in its config. Never an
unexpected exception (a traceback), never a value silently dropped.
"""

from __future__ import annotations

import copy
import dataclasses
import math

import pytest
from hydra._internal.config_loader_impl import ConfigLoaderImpl
from hydra.core.override_parser.overrides_parser import OverridesParser
from omegaconf import OmegaConf

from prr_experiments.config.build import ConfigError
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.overrides import (
    COMPOSITION_ERRORS,
    check_overrides,
    explain,
    option_schemas,
)
from prr_experiments.sim.records import RunStatus

#: What a user might type by mistake, as Hydra override values.
BAD_VALUES = ("nan", "inf", "-inf", "0", "-1", "1e300", "abc", "[1,2]", "[]")
RUN_STATUSES = {status.name.lower() for status in RunStatus}
#: Each group's options that the walk composes (one per schema).
OPTIONS = {
    "robot": ["prr_default"],
    "payload": ["none"],
    "trajectory": ["paper", "paper_eq25_literal", "point_to_point", "circle", "multisine"],
    "controller": [
        "as",
        "adaptive",
        "adaptive_matched",
        "pd",
        "as_diagonal",
        "cross_coupled",
        "cross_coupled_diagonal",
        "contouring",
        "contouring_diagonal",
    ],
    "estimator": ["composite"],
    "sim": ["default"],
    "friction": ["coulomb", "stribeck", "lugre"],
    "disturbance": ["step", "impulse", "periodic", "white_noise"],
    "actuator": ["ideal", "lag"],
    "mismatch": ["parameters", "calibration"],
}
SHORT = "sim.duration=0.002"  # keeps each accepted run to 21 samples


def _keys(schema_type, prefix):
    """Every leaf key of a schema (nested schemas such as ``sim.sensor`` included)."""
    for item in dataclasses.fields(schema_type):
        if item.name == "name":
            continue  # a label: any string is a valid one
        default = (
            item.default_factory() if item.default_factory is not dataclasses.MISSING else None
        )
        if dataclasses.is_dataclass(default):
            yield from _keys(type(default), f"{prefix}.{item.name}")
        else:
            yield f"{prefix}.{item.name}"


def _cases():
    shipped = option_schemas()
    for group, options in OPTIONS.items():
        for option in options:
            yield group, option, sorted(_keys(shipped[group][option], group))


def _outcome(overrides, base):
    """``("refused", message)`` or ``("run", (config, metrics))``, as prr-run would end.

    ``base`` is the config Hydra composes for the group choice and ``SHORT``; the key's
    override is applied to a copy by Hydra's own override step (composing afresh for each
    of the hundreds of cases would take minutes and give the same config).
    """
    problem = check_overrides(overrides)
    if problem:
        return "refused", problem
    cfg = copy.deepcopy(base)
    try:
        parsed = OverridesParser.create().parse_overrides(overrides[1:2])
        ConfigLoaderImpl._apply_overrides_to_config(parsed, cfg)
    except COMPOSITION_ERRORS as error:
        return "refused", explain(error)
    try:
        outcome = run_experiment(cfg)
    except ConfigError as error:
        return "refused", str(error)
    return "run", (cfg, outcome.metrics)


def _same(composed, typed):
    """Whether the config holds the typed value (floats compared as numbers)."""
    try:
        expected = float(typed)
    except ValueError:
        return str(composed) == typed
    if isinstance(composed, bool):
        return float(composed) == expected
    if isinstance(composed, int | float):
        return float(composed) == expected or (math.isnan(expected) and math.isnan(composed))
    return False


@pytest.mark.slow
@pytest.mark.parametrize(("group", "option", "keys"), list(_cases()), ids=lambda v: str(v)[:40])
def test_every_key_refuses_or_runs_every_bad_value(group, option, keys):
    bases = {
        short: load_config([f"{group}={option}", *([SHORT] if short else [])])
        for short in (True, False)
    }
    for base in bases.values():
        OmegaConf.set_struct(base, True)  # as Hydra does before applying overrides
    refused = ran = 0
    for key in keys:
        for value in BAD_VALUES:
            overrides = [f"{group}={option}", f"{key}={value}"]
            short = key != "sim.duration"
            if short:
                overrides.append(SHORT)
            kind, detail = _outcome(overrides, bases[short])
            case = " ".join(overrides)
            if kind == "refused":
                refused += 1
                message = detail
                assert key in message or key.rsplit(".", 1)[0] in message, (case, message)
                assert "allowed" in message or "not a key" in message, (case, message)
                continue
            ran += 1
            cfg, metrics = detail
            assert metrics["status"] in RUN_STATUSES, (case, metrics["status"])
            assert (metrics["status"] == "completed") == (metrics["reason"] == ""), case
            composed = OmegaConf.select(cfg, key)
            if not OmegaConf.is_config(composed):
                assert _same(composed, value), (case, composed)
    assert refused > 0 and refused + ran == len(keys) * len(BAD_VALUES)
