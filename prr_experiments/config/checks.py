"""Checks of config values the way the user typed them.

Every function takes the full config key, the value as composed and what is allowed, and
raises :class:`ConfigError` whose message names all three (``robot.side = 0.0 is not allowed:
a number in (0, 10] (m)``). They return plain floats and numpy arrays for the builders.
"""

from __future__ import annotations

import difflib
import math
from collections.abc import Sequence

import numpy as np
from omegaconf import DictConfig, ListConfig, OmegaConf


class ConfigError(ValueError):
    """A config value that is not allowed; the message names key, value and what is allowed."""


def plain(value):
    """A composed config value as plain Python (lists, dicts, scalars)."""
    if isinstance(value, DictConfig | ListConfig):
        return OmegaConf.to_container(value, resolve=True)
    return value


def shown(value) -> str:
    """The value as the user would recognise it in a message."""
    value = plain(value)
    return repr(value) if isinstance(value, str) else str(value)


def _is_number(value) -> bool:
    return isinstance(value, int | float | np.integer | np.floating) and not isinstance(value, bool)


def _range_text(low, high, low_open, high_open, unit) -> str:
    low_text = "-inf" if low is None else f"{low:g}"
    high_text = "inf" if high is None else f"{high:g}"
    bracket = ("(" if low_open or low is None else "[") + low_text + ", " + high_text
    bracket += ")" if high_open or high is None else "]"
    return f"a number in {bracket}" + (f" ({unit})" if unit else "")


def number(
    key: str,
    value,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    high_open: bool = False,
    unit: str = "",
) -> float:
    """A finite number within ``[low, high]`` (open ends where asked)."""
    allowed = _range_text(low, high, low_open, high_open, unit)
    if not _is_number(value) or not math.isfinite(float(value)):
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    value = float(value)
    too_low = low is not None and (value <= low if low_open else value < low)
    too_high = high is not None and (value >= high if high_open else value > high)
    if too_low or too_high:
        raise ConfigError(f"{key} = {value!r} is not allowed: {allowed}")
    return value


def integer(key: str, value, low: int, high: int, unit: str = "") -> int:
    """An integer in ``[low, high]``."""
    allowed = f"an integer in [{low}, {high}]" + (f" ({unit})" if unit else "")
    if isinstance(value, float) and value.is_integer():
        value = int(value)
    if not isinstance(value, int | np.integer) or isinstance(value, bool):
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    if not low <= value <= high:
        raise ConfigError(f"{key} = {value!r} is not allowed: {allowed}")
    return int(value)


def choice(key: str, value, allowed: Sequence[str]) -> str:
    """One of ``allowed`` (strings)."""
    if value not in allowed:
        raise ConfigError(f"{key} = {shown(value)} is not allowed; allowed: {list(allowed)}")
    return value


def vector(key: str, value, length: int, what: str = "numbers") -> np.ndarray:
    """A list of ``length`` finite numbers, as a float array."""
    items = plain(value)
    allowed = f"a list of {length} finite {what}"
    if not isinstance(items, list) or len(items) != length:
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    if not all(_is_number(item) and math.isfinite(float(item)) for item in items):
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    return np.array(items, dtype=float)


def matrix(
    key: str, value, rows: int, columns: int | None = None, what: str = "numbers"
) -> np.ndarray:
    """``rows`` lists of ``columns`` finite numbers (``columns`` None: any equal length >= 1)."""
    items = plain(value)
    width = "" if columns is None else f"{columns} "
    allowed = f"a list of {rows} lists of {width}finite {what}"
    if columns is None:
        allowed += " (all of one length)"
    if not isinstance(items, list) or len(items) != rows:
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    lengths = {len(row) if isinstance(row, list) else -1 for row in items}
    if len(lengths) != 1 or min(lengths) < 1 or (columns is not None and lengths != {columns}):
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    if not all(_is_number(x) and math.isfinite(float(x)) for row in items for x in row):
        raise ConfigError(f"{key} = {shown(value)} is not allowed: {allowed}")
    return np.array(items, dtype=float)


def unknown_key_message(
    key: str, valid: Sequence[str], where: str, owners: Sequence[str] = ()
) -> str:
    """``controller.Kr is not a key of controller 'as'. Did you mean controller.K_r? ...``;
    ``owners``: the other options that do have the key (then no guess is offered)."""
    group, _, leaf = key.rpartition(".")
    prefix = f"{group}." if group else ""
    if owners:
        return (
            f"{key} is not a key of {where} (it is one of {', '.join(map(repr, owners))}). "
            "Valid keys: " + ", ".join(f"{prefix}{name}" for name in valid)
        )
    close = difflib.get_close_matches(leaf, list(valid), n=1, cutoff=0.5)
    if not close:
        lowered = {name.lower().replace("_", ""): name for name in valid}
        match = lowered.get(leaf.lower().replace("_", ""))
        close = [match] if match else []
    hint = f" Did you mean {prefix}{close[0]}?" if close else ""
    return f"{key} is not a key of {where}.{hint} Valid keys: " + ", ".join(
        f"{prefix}{name}" for name in valid
    )
