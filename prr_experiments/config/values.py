"""The one checker of a config node's values: every key against the spec its schema field
declares (:mod:`prr_experiments.config.keys`), in the schema's order."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Any

from omegaconf import DictConfig, OmegaConf

from prr_experiments.allowed import ALLOWED, NotAllowed, resolved
from prr_experiments.config.checks import ConfigError, plain
from prr_experiments.config.keys import SOURCE


@dataclass(frozen=True)
class Checked:
    """A node's values after their checks, for its builder.

    Attributes
    ----------
    path : str
        The node's key (``sim``, ``sim.sensor``).
    values : dict
        Key -> value: numbers as float, integers as int, lists as tuples of floats (of tuples,
        for lists of lists), a nested node as its own :class:`Checked`; keys without a spec
        and null values as composed.
    typed : dict
        Key -> the value as composed (plain Python), for messages that show what was typed.
    sources : dict
        Key -> the settings field it is (keys declared with ``setting``).
    """

    path: str
    values: dict[str, Any]
    typed: dict[str, Any]
    sources: dict[str, str]

    def __getitem__(self, key: str) -> Any:
        return self.values[key]

    def as_settings(self) -> dict[str, Any]:
        """The values of the keys that are settings fields, under the fields' names."""
        return {field: self.values[key] for key, field in self.sources.items()}


def checked(node: DictConfig, path: str) -> Checked:
    """Check every key of ``node`` (its schema's fields, nested nodes included).

    Raises
    ------
    ConfigError
        The first key, in the schema's order, whose value its spec refuses.
    """
    typed = plain(node)
    values: dict[str, Any] = {}
    sources: dict[str, str] = {}
    for item in dataclasses.fields(OmegaConf.get_type(node)):
        name = item.name
        if SOURCE in item.metadata:
            sources[name] = item.metadata[SOURCE]
        child = node._get_node(name)
        if isinstance(child, DictConfig) and dataclasses.is_dataclass(OmegaConf.get_type(child)):
            values[name] = checked(child, f"{path}.{name}")
            continue
        value = typed[name]
        spec = item.metadata.get(ALLOWED)
        if spec is None or value is None:
            values[name] = value
            continue
        try:
            values[name] = resolved(spec, values).check(f"{path}.{name}", value)
        except NotAllowed as error:
            raise ConfigError(str(error)) from error
    return Checked(path, values, typed, sources)
