"""What a setting allows, written once where the setting is declared.

A spec (:class:`Number`, :class:`Integer`, :class:`OneOf`, :class:`Numbers`, :class:`Names`)
sits in a dataclass field's metadata (:func:`limited`). The friendly settings below the config
layer (``sim/settings.py``, ``sim/effects.py``, ``control/``) check their fields against it in
``__post_init__`` (:func:`check_fields`); the config schemas read the same field's spec for
their key (``prr_experiments.config.keys.setting``), so a range, its unit and its words exist
once. Every refusal reads ``<key> = <value> is not allowed: <what is allowed>``.

This module uses only the standard library and numpy: it sits below ``robot/``, ``control/``,
``sim/`` and ``config/``, and imports none of them.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

#: The metadata key of a field's spec.
ALLOWED = "prr_allowed"


class NotAllowed(ValueError):
    """A value outside what its setting allows; the message names key, value and the spec."""


def _as_lists(value):
    """Tuples and arrays as lists (nested too), so that shapes and messages are uniform."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, tuple | list):
        return [_as_lists(item) for item in value]
    return value


def shown(value) -> str:
    """The value as a user would recognise it in a message (strings quoted, tuples as lists)."""
    value = _as_lists(value)
    return repr(value) if isinstance(value, str) else str(value)


def is_number(value) -> bool:
    """A real number that is not a bool (``True`` is an int to Python, not a number here)."""
    kind = type(value)
    if kind is float or kind is int:  # the common case first: this runs for every setting
        return True
    return isinstance(value, int | float | np.integer | np.floating) and kind is not bool


def _refuse(key: str, value, allowed: str, shown_value: str | None = None) -> NotAllowed:
    text = shown(value) if shown_value is None else shown_value
    return NotAllowed(f"{key} = {text} is not allowed: {allowed}")


@dataclass(frozen=True)
class Number:
    """A finite number in ``[low, high]`` (None: unbounded; ``*_open``: that end excluded)."""

    low: float | None = None
    high: float | None = None
    low_open: bool = False
    high_open: bool = False
    unit: str = ""

    @property
    def text(self) -> str:
        low = "-inf" if self.low is None else f"{self.low:g}"
        high = "inf" if self.high is None else f"{self.high:g}"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        return f"a number in {left}{low}, {high}{right}" + (f" ({self.unit})" if self.unit else "")

    def holds(self, value: float) -> bool:
        """Whether the float ``value`` is finite and inside."""
        if not math.isfinite(value):
            return False
        if self.low is not None and (value <= self.low if self.low_open else value < self.low):
            return False
        return self.high is None or (value < self.high if self.high_open else value <= self.high)

    def check(self, key: str, value) -> float:
        # A value of the wrong kind is shown as typed, one out of range as the float it is.
        number = float(value) if is_number(value) else math.nan
        if not math.isfinite(number):
            raise _refuse(key, value, self.text)
        if not self.holds(number):
            raise _refuse(key, value, self.text, repr(number))
        return number


@dataclass(frozen=True)
class Integer:
    """An integer in ``[low, high]`` (a float with an integer value counts as one)."""

    low: int
    high: int
    unit: str = ""

    @property
    def text(self) -> str:
        return f"an integer in [{self.low}, {self.high}]" + (f" ({self.unit})" if self.unit else "")

    def check(self, key: str, value) -> int:
        if type(value) is int and self.low <= value <= self.high:
            return value  # the common case, at once: this runs for every setting
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        if not isinstance(value, int | np.integer) or isinstance(value, bool):
            raise _refuse(key, value, self.text)
        if not self.low <= value <= self.high:
            raise _refuse(key, value, self.text, repr(value))
        return int(value)


@dataclass(frozen=True)
class OneOf:
    """One of ``options``."""

    options: tuple

    def check(self, key: str, value):
        if value not in self.options:
            raise NotAllowed(
                f"{key} = {shown(value)} is not allowed; allowed: {list(self.options)}"
            )
        return value


@dataclass(frozen=True)
class Numbers:
    """A list of ``shape[0]`` finite numbers, or of ``shape[0]`` lists of ``shape[1]`` of them
    (``shape[1]`` None: any one length >= 1); each inside ``each`` when given, which
    ``each_text`` then says in words."""

    shape: tuple[int] | tuple[int, int | None]
    what: str = "numbers"
    each: Number | None = None
    each_text: str = ""

    @property
    def text(self) -> str:
        if len(self.shape) == 1:
            return f"a list of {self.shape[0]} finite {self.what}"
        rows, columns = self.shape
        width = "" if columns is None else f"{columns} "
        text = f"a list of {rows} lists of {width}finite {self.what}"
        return text + (" (all of one length)" if columns is None else "")

    def _floats(self, value) -> tuple | None:
        """``value`` as a tuple of finite floats (of tuples, for a list of lists) of this
        shape, or None."""
        if isinstance(value, np.ndarray):
            value = value.tolist()
        if not isinstance(value, list | tuple) or len(value) != self.shape[0]:
            return None
        if len(self.shape) == 1:
            return _finite_floats(value)
        rows = tuple(
            _finite_floats(row) if isinstance(row, list | tuple) else None for row in value
        )
        lengths = {-1 if row is None else len(row) for row in rows}
        columns = self.shape[1]
        if len(lengths) != 1 or min(lengths) < 1 or (columns is not None and lengths != {columns}):
            return None
        return rows

    def check(self, key: str, value) -> tuple:
        """The values as a tuple of floats (of tuples, for a list of lists)."""
        checked = self._floats(value)
        if checked is None:
            raise _refuse(key, value, self.text)
        if self.each is not None:
            flat = checked if len(self.shape) == 1 else [x for row in checked for x in row]
            if not all(map(self.each.holds, flat)):
                raise _refuse(key, value, self.each_text or f"each entry {self.each.text}")
        return checked


def _finite_floats(items) -> tuple[float, ...] | None:
    """``items`` as a tuple of floats if each is a finite number, else None."""
    out = []
    for item in items:
        if not is_number(item):
            return None
        number = float(item)
        if not math.isfinite(number):
            return None
        out.append(number)
    return tuple(out)


@dataclass(frozen=True)
class Names:
    """A non-empty list of names, each one of ``options``."""

    options: tuple[str, ...]

    def check(self, key: str, value) -> tuple[str, ...]:
        items = _as_lists(value)
        if not isinstance(items, list) or not items:
            raise _refuse(key, value, f"a non-empty list of names from {list(self.options)}")
        unknown = [name for name in items if name not in self.options]
        if unknown:
            raise _refuse(key, value, f"unknown {unknown}; allowed: {list(self.options)}")
        return tuple(items)


@dataclass(frozen=True)
class Depends:
    """A spec that depends on the other fields' values (``spec_of(values)``, ``values`` a
    mapping of field name to value; a config key sees the checked values of the keys before
    it)."""

    spec_of: Callable[[Mapping[str, Any]], Number | Integer | OneOf | Numbers | Names]


Spec = Number | Integer | OneOf | Numbers | Names | Depends

#: A random generator's seed.
SEED = Integer(0, 2**62)


def limited(default, spec: Spec) -> Any:
    """A dataclass field with ``default`` (a tuple stays as given) that allows ``spec``."""
    return dataclasses.field(default=default, metadata={ALLOWED: spec})


def resolved(spec: Spec, values: Mapping[str, Any]):
    """``spec`` itself, or what a :class:`Depends` gives for ``values``."""
    return spec.spec_of(values) if isinstance(spec, Depends) else spec


@functools.cache
def _specs(settings_type: type, prefix: str) -> tuple[tuple[str, str, Spec, Any], ...]:
    """(field, key, spec, default) of each field of ``settings_type`` with a spec, each
    default checked here once (a default its own spec refuses is a bug of the class)."""
    specs = []
    for item in dataclasses.fields(settings_type):
        if ALLOWED not in item.metadata:
            continue
        key, spec, default = f"{prefix}.{item.name}", item.metadata[ALLOWED], item.default
        if not isinstance(spec, Depends) and default not in (None, dataclasses.MISSING):
            spec.check(key, default)
        specs.append((item.name, key, spec, default))
    return tuple(specs)


def check_fields(settings, prefix: str) -> None:
    """Check every field of the dataclass instance ``settings`` that has a spec; ``prefix``
    makes the key (``sim`` -> ``sim.threads``). A field that holds its default object passes
    (checked once, :func:`_specs`; None only where the default is None), unless its spec
    depends on the other fields.

    Raises
    ------
    NotAllowed
        The first field, in declaration order, whose value its spec refuses.
    """
    values = vars(settings)
    for name, key, spec, default in _specs(type(settings), prefix):
        value = values[name]
        if type(spec) is Depends:
            if value is None and default is None:
                continue
            spec = spec.spec_of(values)
        elif value is default:
            continue
        spec.check(key, value)
