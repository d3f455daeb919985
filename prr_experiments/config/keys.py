"""How a schema declares a key: its default, what it allows and when it applies, once.

``key(default, spec, applies)`` declares a key of the config alone; ``setting(source, name)``
declares a key that is an argument of the object its option builds: a friendly settings
dataclass's field, whose default and spec are read from that field (so the range is the one
the dataclass itself checks, see :mod:`prr_experiments.allowed`), or a factory's keyword; the
builders pass it on under that name
(:meth:`prr_experiments.config.values.Checked.as_settings`). ``applies`` says under which other
setting of the same node the key matters (:func:`when`); a value set where it does not is
refused up front, since the run would ignore it.
"""

from __future__ import annotations

import dataclasses
import inspect
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from prr_experiments.allowed import ALLOWED, Number, Numbers, Spec

#: Metadata keys: when the key applies, and the settings field the key is.
APPLIES = "prr_applies"
SOURCE = "prr_source"
_FROM_SOURCE = object()


@dataclass(frozen=True)
class Applies:
    """The condition under which a key matters: ``holds(node)`` on the key's own node (a
    mapping of its sibling keys), and in words, with ``{path}`` for the node's key path."""

    holds: Callable[[Mapping[str, Any]], bool]
    words: str

    def text(self, path: str) -> str:
        return self.words.format(path=path)


def _literal(value) -> str:
    """A value as typed on the command line: ``true``, ``'scipy'``."""
    if isinstance(value, bool):
        return str(value).lower()
    return repr(value)


def when(sibling: str, *values, other_than: bool = False) -> Applies:
    """Applies when ``sibling`` is one of ``values`` (``other_than``: is none of them)."""
    listed = " or ".join(_literal(value) for value in values)
    relation = "other than" if other_than else "="

    def holds(node: Mapping[str, Any]) -> bool:
        return (node.get(sibling) in values) != other_than

    return Applies(holds, f"{{path}}.{sibling} {relation} {listed}")


def both(first: Applies, second: Applies) -> Applies:
    """Applies when ``first`` and ``second`` both hold."""
    return Applies(
        lambda node: first.holds(node) and second.holds(node), f"{first.words} and {second.words}"
    )


def _default_field(default, metadata: dict) -> Any:
    # Mutable defaults need a factory; a tuple (a friendly dataclass's default) becomes the
    # list OmegaConf wants, nested ones too.
    if isinstance(default, tuple | list):
        as_list = [list(row) if isinstance(row, tuple | list) else row for row in default]
        return dataclasses.field(
            default_factory=lambda: [list(r) if isinstance(r, list) else r for r in as_list],
            metadata=metadata,
        )
    return dataclasses.field(default=default, metadata=metadata)


def key(default, spec: Spec | None = None, applies: Applies | None = None) -> Any:
    """A schema field of the config alone: ``default``, what it allows, when it applies."""
    metadata = {ALLOWED: spec} if spec is not None else {}
    if applies is not None:
        metadata[APPLIES] = applies
    return _default_field(default, metadata)


def setting(
    source,
    name: str,
    default=_FROM_SOURCE,
    spec: Spec | None = None,
    applies: Applies | None = None,
    **narrowed,
) -> Any:
    """A schema field that is ``source``'s ``name``, which the builder passes it as
    (:meth:`~prr_experiments.config.values.Checked.as_settings`).

    ``source`` is a dataclass or a factory; its field or keyword gives the default (unless
    ``default`` is given). What the key allows is the field's spec, where a friendly settings
    dataclass declares one (:func:`prr_experiments.allowed.limited`), else ``spec``.
    ``narrowed`` replaces attributes of a :class:`~prr_experiments.allowed.Number` spec, or
    of each entry of a :class:`~prr_experiments.allowed.Numbers` one, where the config allows
    less than the settings do (``low_open=True``: zero means "off" there, but the option is
    the effect; ``high``: what is typed stays physical, a drawn value may exceed it).
    """
    if default is _FROM_SOURCE:
        default = defaults_of(source)[name]
    if dataclasses.is_dataclass(source):
        field = next(item for item in dataclasses.fields(source) if item.name == name)
        if spec is not None and ALLOWED in field.metadata:
            raise TypeError(f"{source.__name__}.{name} says what it allows; do not say it twice")
        spec = field.metadata.get(ALLOWED, spec)
    if narrowed:
        spec = _narrowed(spec, narrowed, f"{source.__name__}.{name}")
    metadata = {SOURCE: name}
    if spec is not None:
        metadata[ALLOWED] = spec
    if applies is not None:
        metadata[APPLIES] = applies
    return _default_field(default, metadata)


def _narrowed(spec: Spec | None, narrowed: dict[str, Any], where: str) -> Spec:
    """``spec`` with the attributes ``narrowed`` of its number (of each entry, for a list)."""
    if isinstance(spec, Number):
        return dataclasses.replace(spec, **narrowed)
    if isinstance(spec, Numbers):
        each = dataclasses.replace(spec.each or Number(), **narrowed)
        return dataclasses.replace(spec, each=each, each_text=f"{spec.text}, each {each.text}")
    raise TypeError(f"{where}: only a Number or Numbers can be narrowed")


def defaults_of(source) -> dict[str, Any]:
    """Default values of a dataclass's fields or a function's keyword parameters."""
    if dataclasses.is_dataclass(source):
        out = {}
        for item in dataclasses.fields(source):
            if item.default is not dataclasses.MISSING:
                out[item.name] = item.default
            elif item.default_factory is not dataclasses.MISSING:
                out[item.name] = item.default_factory()
        return out
    return {
        name: parameter.default
        for name, parameter in inspect.signature(source).parameters.items()
        if parameter.default is not inspect.Parameter.empty
    }
