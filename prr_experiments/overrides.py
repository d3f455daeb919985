"""Command-line overrides checked before Hydra composes anything, and Hydra's composition
errors in the project's words (the key, the value, what is allowed, exit status 2).

Hydra refuses a key that is not in the option's schema with "Could not override ... To append
to your config use +key=value"; that advice is wrong here (``+`` does not bypass a schema:
:func:`prr_experiments.config.build.check_config` refuses added keys too). In a multirun,
Hydra would refuse such a key only when it composes the first job it does not fit, after
the jobs before it ran; :func:`check_overrides` refuses the whole sweep up front.
"""

from __future__ import annotations

import dataclasses
import functools
import re
import typing
from importlib import resources
from pathlib import Path

import yaml
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.core.override_parser.types import Glob
from hydra.errors import HydraException, MissingConfigException
from omegaconf.errors import OmegaConfBaseException

from prr_experiments.allowed import ALLOWED
from prr_experiments.config import schema
from prr_experiments.config.checks import unknown_key_message

_SCHEMA_ENTRY = re.compile(r"^/schema/(\w+)/(\w+)@_here_$")


@functools.cache
def _primary_defaults() -> dict[str, str]:
    """The default option of each group (``conf/config.yaml``)."""
    text = resources.files("prr_experiments.conf").joinpath("config.yaml").read_text()
    chosen = {}
    for entry in yaml.safe_load(text)["defaults"]:
        if isinstance(entry, dict):
            chosen.update({str(k): str(v) for k, v in entry.items() if v is not None})
    return chosen


@functools.cache
def option_schemas() -> dict[str, dict[str, type]]:
    """The schema of every shipped option, read from the defaults list of its YAML."""
    root = Path(str(resources.files("prr_experiments.conf")))
    out: dict[str, dict[str, type]] = {}
    for group in schema.OPTION_SCHEMAS:
        out[group] = {}
        for path in sorted((root / group).glob("*.yaml")):
            for entry in yaml.safe_load(path.read_text()).get("defaults", []):
                match = _SCHEMA_ENTRY.match(str(entry))
                if match and match.group(1) == group:
                    out[group][path.stem] = schema.OPTION_SCHEMAS[group][match.group(2)]
    return out


def _fields(schema_type: type) -> dict[str, object]:
    hints = typing.get_type_hints(schema_type)
    return {item.name: hints[item.name] for item in dataclasses.fields(schema_type)}


def _missing_key(schema_type: type, path: list[str]) -> tuple[str, type] | None:
    """The first segment of ``path`` that ``schema_type`` lacks (with the schema it belongs
    to), None if the whole path exists."""
    fields = _fields(schema_type)
    head, rest = path[0], path[1:]
    if head not in fields:
        return head, schema_type
    if rest and dataclasses.is_dataclass(fields[head]):
        return _missing_key(fields[head], rest)
    return None


def _values(override) -> list[str]:
    """The values an override takes; a ``glob(...)`` of a group, the shipped options it
    matches (Hydra expands it against every option, which needs its config loader)."""
    if isinstance(override.value(), Glob):
        return override.value().filter(sorted(option_schemas().get(override.key_or_group, {})))
    if override.is_sweep_override():
        return [str(value) for value in override.sweep_string_iterator()]
    return [str(override.value())]


def _field_type(schema_type: type, path: list[str]):
    fields = _fields(schema_type)
    hint = fields[path[0]]
    if len(path) > 1 and dataclasses.is_dataclass(hint):
        return _field_type(hint, path[1:])
    return hint


def _bad_bool(key: str, override) -> str | None:
    """OmegaConf reads any integer as a bool (-1 is true); only true/false, 1/0 are meant."""
    if isinstance(override.value(), Glob):
        return None  # options of a group, not values of a key: Hydra refuses it when composing
    values = list(override.sweep_iterator()) if override.is_sweep_override() else [override.value()]
    for value in values:
        if (
            isinstance(value, bool)
            or value in (0, 1)
            or (
                isinstance(value, str)
                and value.lower() in ("true", "false", "yes", "no", "on", "off")
            )
        ):
            continue
        return f"{key} = {value!r} is not allowed: true or false"
    return None


def check_overrides(overrides: list[str]) -> str | None:
    """The first problem with the command line's overrides, or None.

    Refused: a key that is not in the schema of the option it applies to (with or without
    ``+``), and removing a key (``~``). A group whose option is unknown here (a user's
    ``--config-dir`` option, or one chosen by an experiment preset) is left to the checks
    after composition.
    """
    parsed = OverridesParser.create().parse_overrides(overrides)
    shipped = option_schemas()
    chosen = {group: [option] for group, option in _primary_defaults().items()}
    presets = any(o.key_or_group == "experiment" for o in parsed)
    for override in parsed:
        if override.key_or_group in schema.OPTION_SCHEMAS and override.package is None:
            chosen[override.key_or_group] = _values(override)
    for override in parsed:
        key = override.key_or_group
        group, _, rest = key.partition(".")
        if override.is_hydra_override() or group not in schema.OPTION_SCHEMAS or not rest:
            continue
        if override.is_delete():
            return f"~{key}: removing a key is not allowed (every key of the {group} is used)"
        explicit = any(o.key_or_group == group for o in parsed)
        if presets and not explicit:
            continue
        for option in chosen.get(group, []):
            schema_type = shipped[group].get(option)
            if schema_type is None:
                continue
            missing = _missing_key(schema_type, rest.split("."))
            if missing is None:
                hint = str(_field_type(schema_type, rest.split(".")))
                if "bool" in hint and (problem := _bad_bool(key, override)):
                    return problem
                continue
            if missing is not None:
                _, owner = missing
                prefix = key[: key.rfind(".")]
                where = f"{group} {option!r}"
                if owner is not schema_type:
                    where += f" ({prefix})"
                owners = [
                    other
                    for other, other_type in shipped[group].items()
                    if _missing_key(other_type, rest.split(".")) is None
                ]
                message = unknown_key_message(key, list(_fields(owner)), where, owners)
                if len(chosen[group]) > 1:
                    message += (
                        f". In a sweep over {group}={','.join(chosen[group])}, sweep "
                        f"{key} in a separate multirun with the {group}s it applies to"
                    )
                return message
    return None


def _expected(schema_type: type | None, key: str) -> str:
    """Words for the type a schema field takes."""
    hint = None
    if schema_type is not None and dataclasses.is_dataclass(schema_type):
        hint = _fields(schema_type).get(key)
    text = str(hint)
    if hint is None:
        return "a value of the key's type"
    nullable = "None" in text
    if "list" in text:
        kind = "a list"
    elif "bool" in text:
        kind = "true or false"
    elif "int" in text:
        kind = "an integer"
    elif "float" in text:
        kind = "a number"
    elif "str" in text:
        kind = "a string"
    else:
        kind = f"a value of type {text}"
    return f"null or {kind}" if nullable else kind


def _scalar_for_list(key: str, owner: type, leaf: str, value) -> str:
    """One value typed for a list key (``friction.coulomb=10``): refused, saying the list to
    write. A scalar is not read as "the same for every entry": ``friction.coulomb=10,10,10``
    is then a sweep of three values in Hydra's syntax, not a list, and one spelling of a
    list for the command line, config files and sweeps keeps that visible."""
    item = next(item for item in dataclasses.fields(owner) if item.name == leaf)
    spec = item.metadata.get(ALLOWED)
    wanted = getattr(spec, "text", "a list")
    shape = getattr(spec, "shape", ())
    message = f"{key} = {value!r} is not allowed: {wanted}, not one value"
    if len(shape) == 1:
        message += f"; the same on each: {key}=[{','.join([str(value)] * shape[0])}]"
    return message


def explain(error: BaseException) -> str:
    """A composition error as ``<key> = <value> is not allowed: <what is allowed>``."""
    if isinstance(error, MissingConfigException):
        text = str(error)
        found = re.search(r"Could not find '([\w/]+)/([^']+)'", text)
        options = re.findall(r"^\t(\S+)$", text, flags=re.MULTILINE)
        if found:
            allowed = ", ".join(options) if options else "see prr-run --help"
            return (
                f"{found.group(1)}={found.group(2)} is not an option of the {found.group(1)} "
                f"group; allowed: {allowed}"
            )
        return text.splitlines()[0]
    cause = error
    while cause is not None and not isinstance(cause, OmegaConfBaseException):
        cause = cause.__cause__ or cause.__context__
    if cause is None:
        return str(error).splitlines()[0] if str(error) else type(error).__name__
    in_file = re.match(r"In '([^']+)'", str(error))
    where_file = f" (in config file {in_file.group(1)}.yaml)" if in_file else ""
    full_key = getattr(cause, "full_key", None) or "?"
    owner = getattr(cause, "object_type", None)
    leaf = re.sub(r"\[\d+\]$", "", full_key).rpartition(".")[2]
    group = full_key.partition(".")[0]
    bases = {"controller": schema.ControllerConfig, "trajectory": schema.TrajectoryConfig}
    if owner is not None and owner is bases.get(group):
        options = "|".join(schema.OPTION_SCHEMAS[group])
        return (
            f"{full_key} is not a key of {owner.__name__}{where_file}: an option's YAML names "
            f"its schema first, as the shipped ones do: defaults: "
            f"[/schema/{group}/<{options}>@_here_, _self_]"
        )
    if type(cause).__name__ in ("ConfigAttributeError", "ConfigKeyError") and owner is not None:
        if dataclasses.is_dataclass(owner):
            where = next(
                (
                    f"{group} {option!r}"
                    for group, options in option_schemas().items()
                    for option, kind in options.items()
                    if kind is owner
                ),
                owner.__name__,
            )
            return unknown_key_message(full_key, list(_fields(owner)), where) + where_file
    if type(cause).__name__ == "ConfigTypeError" and "deletion" in str(cause):
        return f"~{full_key}: removing a key is not allowed"
    value = getattr(cause, "value", None)
    if "is not a ListConfig" in str(cause) and dataclasses.is_dataclass(owner):
        return _scalar_for_list(full_key, owner, leaf, value) + where_file
    expected = _expected(owner if dataclasses.is_dataclass(owner) else None, leaf)
    if "[" in full_key:
        expected = "a list of numbers" if "Float" in str(cause) else f"entries of {expected}"
    shown = repr(value) if value is not None else "this value"
    detail = str(cause).splitlines()[0]
    return f"{full_key} = {shown} is not allowed: {expected} ({detail}){where_file}"


#: Hydra's exceptions that mean "the command line or a config file is wrong".
COMPOSITION_ERRORS = (HydraException, OmegaConfBaseException)
