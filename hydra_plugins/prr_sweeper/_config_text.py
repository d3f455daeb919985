"""``OmegaConf.to_yaml`` for the ``.hydra`` files of a sweep's jobs, item by item.

The jobs of a sweep differ in a few keys, and PyYAML (pure Python) spends most of a job's
``.hydra`` files on the keys that do not change. A block mapping's YAML is its items' YAML one
after the other (each item starts in column 0 of a new line at the mapping's indentation, its
nested mapping's items likewise two columns in; a config holds no object twice, so PyYAML
writes no aliases), so each item's text is rendered once and reused while the item's value is
the same (its ``repr``, which tells ``1``, ``1.0``, ``True`` and ``"1"`` apart); a changed item
holding a mapping reuses its unchanged items in turn. ``tests/hydra_plugins/test_job.py``
checks the result against ``OmegaConf.to_yaml`` byte for byte.
"""

import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf._utils import get_omega_conf_dumper


def _dump(data) -> str:
    """``OmegaConf.to_yaml``'s ``yaml.dump`` call (OmegaConf 2.3, ``sort_keys=False``)."""
    return yaml.dump(
        data,
        default_flow_style=False,
        allow_unicode=True,
        sort_keys=False,
        Dumper=get_omega_conf_dumper(),
    )


def _nested(scope: tuple, item: dict) -> dict:
    for outer in reversed(scope):
        item = {outer: item}
    return item


class ConfigText:
    """``OmegaConf.to_yaml(config)``, each item rendered once per distinct value."""

    def __init__(self) -> None:
        self._items: dict = {}  # (scope, key) -> (repr of the value, its text)
        self._key_lines: dict = {}  # (scope, key) -> its key's line, None if not one line

    def to_yaml(self, config: DictConfig) -> str:
        """The text ``OmegaConf.to_yaml(config)`` returns."""
        tree = OmegaConf.to_container(config, resolve=False, enum_to_str=True)
        if not isinstance(tree, dict) or not tree:
            return _dump(tree)
        return self._mapping((), tree)

    def _mapping(self, scope: tuple, mapping: dict) -> str:
        return "".join(self._item(scope, key, value) for key, value in mapping.items())

    def _item(self, scope: tuple, key, value) -> str:
        fingerprint = repr(value)
        known = self._items.get((scope, key))
        if known is not None and known[0] == fingerprint:
            return known[1]
        head = self._key_line(scope, key) if isinstance(value, dict) and value else None
        if head is not None:
            text = head + self._mapping((*scope, key), value)
        else:
            # The scope's own lines ("hydra:", ...) come first; the item follows them.
            text = _dump(_nested(scope, {key: value})).split("\n", len(scope))[len(scope)]
        self._items[(scope, key)] = (fingerprint, text)
        return text

    def _key_line(self, scope: tuple, key) -> str | None:
        """``key:`` on its own line, as the item of a mapping; None for a key YAML writes
        otherwise (a long or complex key), whose item is then rendered whole."""
        if (scope, key) not in self._key_lines:
            line = _dump(_nested(scope, {key: {"x": 0}})).split("\n")[len(scope)] + "\n"
            indent = "  " * len(scope)
            plain = isinstance(key, str) and line == f"{indent}{key}:\n"
            quoted = line.startswith(indent) and line.endswith(":\n") and "?" not in line[:1]
            self._key_lines[(scope, key)] = line if plain or (quoted and len(line) < 80) else None
        return self._key_lines[(scope, key)]
