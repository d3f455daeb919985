"""The checks of a whole config before anything is built: keys that are not in their
option's schema (``+controller.Kr=5``) and values set for keys that the other settings make
irrelevant (each key's ``applies`` condition, :func:`prr_experiments.config.keys.when`)."""

from __future__ import annotations

import dataclasses

from omegaconf import DictConfig, OmegaConf

from prr_experiments.config.checks import ConfigError, plain, shown, unknown_key_message
from prr_experiments.config.keys import APPLIES, defaults_of
from prr_experiments.config.schema import NODE_SCHEMAS, OPTION_SCHEMAS, ExperimentConfig


def _unknown_keys(node: DictConfig, path: str, where: str) -> None:
    """Refuse keys of ``node`` that its schema does not have (they came in with ``+``)."""
    schema_type = OmegaConf.get_type(node)
    if schema_type is None or schema_type is dict:
        return
    valid = [f.name for f in dataclasses.fields(schema_type)]
    for key in node:
        if key not in valid:
            raise ConfigError(unknown_key_message(f"{path}.{key}", valid, where))
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _unknown_keys(child, f"{path}.{key}", f"{where} ({path}.{key})")


def _inapplicable(node: DictConfig, path: str) -> None:
    """Refuse a value, other than its default, set for a key of ``node`` (nested nodes too)
    whose condition does not hold: the run would silently ignore it."""
    schema_type = OmegaConf.get_type(node)
    if not dataclasses.is_dataclass(schema_type):
        return
    defaults = defaults_of(schema_type)
    for item in dataclasses.fields(schema_type):
        child = node._get_node(item.name)
        if isinstance(child, DictConfig):
            _inapplicable(child, f"{path}.{item.name}")
        applies = item.metadata.get(APPLIES)
        if applies is None:
            continue
        value = plain(node[item.name])
        if value is None:
            continue
        default = defaults.get(item.name)
        if value == (list(default) if isinstance(default, tuple) else default):
            continue
        if not applies.holds(node):
            raise ConfigError(
                f"{path}.{item.name} = {shown(value)} is not allowed here: it applies only with "
                f"{applies.text(path)}, so this run would ignore it"
            )


def check_config(cfg: DictConfig) -> None:
    """Refuse unknown keys and values that would be ignored, before anything is built."""
    for group in OPTION_SCHEMAS:
        node = cfg.get(group)
        if isinstance(node, DictConfig):
            _unknown_keys(node, group, f"{group} {node.get('name', '?')!r}")
    for name in NODE_SCHEMAS:
        node = cfg.get(name)
        if isinstance(node, DictConfig):
            _unknown_keys(node, name, name)
    valid_top = [f.name for f in dataclasses.fields(ExperimentConfig)]
    for key in cfg:
        if key != "hydra" and key not in valid_top:
            raise ConfigError(unknown_key_message(key, valid_top, "the config"))
    for group in OPTION_SCHEMAS:
        node = cfg.get(group)
        if isinstance(node, DictConfig):
            _inapplicable(node, group)


def check_group(node: DictConfig, group: str) -> None:
    """:func:`check_config`'s checks of one option group's node (``node``, the config's
    ``group``, e.g. ``"controller"``): for a config whose other groups were checked and did
    not change."""
    _unknown_keys(node, group, f"{group} {node.get('name', '?')!r}")
    _inapplicable(node, group)
