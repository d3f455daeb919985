"""Config groups as data: each option's schema and the builder of its object.

A group module (:mod:`prr_experiments.config.groups`) declares its :class:`Group`: the options
by their ConfigStore name (an option's YAML names ``/schema/<group>/<option>@_here_``), each
with its schema and builder. :func:`build` finds a node's builder by its schema (a subclass of
a registered schema builds as that schema), checks the node's values and calls the builder.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig, OmegaConf

from prr_experiments.config.checks import ConfigError, qualified
from prr_experiments.config.values import Checked, checked


@dataclass(frozen=True)
class Option:
    """An option's schema (a dataclass) and its builder, ``builder(values, *context)`` with
    the node's :class:`~prr_experiments.config.values.Checked` values."""

    schema: type
    builder: Callable[..., Any]


@dataclass(frozen=True)
class Group:
    """A config group: ``name`` (its key), ``noun`` (what its object is, with its article:
    ``a friction law``) and its options by ConfigStore name."""

    name: str
    noun: str
    options: dict[str, Option]

    def builder_of(self, schema: type) -> Callable[[Checked], Any] | None:
        """The builder of ``schema`` or of the nearest registered schema it derives from."""
        builders = {option.schema: option.builder for option in self.options.values()}
        return next((builders[base] for base in schema.__mro__ if base in builders), None)


def calls(factory: Callable[..., Any], **fixed) -> Callable[[Checked], Any]:
    """The builder that calls ``factory`` with ``fixed`` and the node's ``setting`` keys."""

    def builder(values: Checked) -> Any:
        return factory(**fixed, **values.as_settings())

    return builder


def build(group: Group, node: DictConfig, *context):
    """The object of ``group``'s node: its values checked, then its option's builder.

    Raises
    ------
    ConfigError
        The node's schema is not one of the group's, a value is not allowed, or the object
        refused what it was built from (its message, qualified with the group).
    """
    schema = OmegaConf.get_type(node)
    builder = group.builder_of(schema)
    if builder is None:
        raise ConfigError(
            f"{group.name} {node.get('name')!r} has the schema {schema.__name__}, which is not "
            f"{group.noun}; allowed: {list(group.options)}"
        )
    values = checked(node, group.name)
    try:
        return builder(values, *context)
    except ConfigError:
        raise
    except ValueError as error:
        raise qualified(group.name, error) from error
