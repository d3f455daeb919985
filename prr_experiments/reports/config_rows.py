"""A job's ``.hydra/config.yaml`` as one flat row (``{"robot.side": 0.1, ...}``), read without
PyYAML's constructor where it differs from the config read before it only in the values of
some one-line ``key: value`` entries (a value sweep's jobs: one line each).

PyYAML builds a job's config (about 120 lines) in about 1 ms even with libyaml's parser (its
constructor is Python): most of a 1,000-job sweep's report. :class:`FlatConfigReader` keeps the
last config it parsed whole: its lines, its flat row, and for each line that holds exactly one
entry of a block mapping, with a one-line scalar value, the flat key that entry gives. A config
with as many lines, whose every differing line is such a line, with the same indentation, that
alone parses as a block mapping of the same key to a scalar, is that config with those values;
any other config (or one with an alias) is parsed whole, and is the next one compared with.
"""

from __future__ import annotations

import json

import yaml
from yaml.nodes import MappingNode, Node, ScalarNode, SequenceNode

#: libyaml's parser where PyYAML has it (ten times PyYAML's own on a job's config).
LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
STR_TAG = "tag:yaml.org,2002:str"


def flatten(tree, prefix: str = "") -> dict:
    """A parsed config as one level: nested keys joined by ``.``, a list as its JSON text."""
    if isinstance(tree, dict):
        out = {}
        for key, value in tree.items():
            out.update(flatten(value, f"{prefix}{key}."))
        return out
    if isinstance(tree, list):
        return {prefix[:-1]: json.dumps(tree)}
    return {prefix[:-1]: tree}


def parse(text: str) -> tuple[Node | None, object]:
    """The YAML node tree of ``text`` and the document built from it (what ``yaml.load(text,
    Loader=LOADER)`` returns), in one pass.

    Raises
    ------
    yaml.YAMLError
        If ``text`` is not one YAML document.
    """
    loader = LOADER(text)
    try:
        node = loader.get_single_node()
        return node, (loader.construct_document(node) if node is not None else None)
    finally:
        loader.dispose()


def entry_lines(node: Node) -> dict[int, tuple[str, str]]:
    """Line (0-based) -> (flat key, key) of every line of ``node``'s text holding one entry of
    a block mapping whose keys, along the way, are all strings, and whose value is a scalar on
    that line. A line holding more than one node's entry, or whose flat key another line also
    gives, is left out; so is every line of a document with an alias (``*name``: one node in
    two places, whose value an unchanged line would then not show)."""
    found: dict[int, list] = {}
    seen: set[int] = set()

    def walk(node: Node, prefix: str, plain_path: bool) -> None:
        if id(node) in seen:
            raise _Aliased
        seen.add(id(node))
        if isinstance(node, SequenceNode):
            for item in node.value:
                walk(item, prefix, False)
        if not isinstance(node, MappingNode):
            return
        for key_node, value_node in node.value:
            string_key = isinstance(key_node, ScalarNode) and key_node.tag == STR_TAG
            path_ok = plain_path and string_key and not node.flow_style
            line = key_node.start_mark.line
            seen.add(id(key_node))
            if isinstance(value_node, ScalarNode):
                if id(value_node) in seen:
                    raise _Aliased
                seen.add(id(value_node))
                one_line = value_node.start_mark.line == value_node.end_mark.line == line
                entry = (f"{prefix}{key_node.value}", key_node.value) if path_ok else None
                found.setdefault(line, []).append(entry if one_line else None)
            else:
                found.setdefault(line, []).append(None)
                walk(value_node, f"{prefix}{key_node.value}.", path_ok)

    try:
        if node is not None:
            walk(node, "", True)
    except _Aliased:
        return {}
    lines = {line: entries[0] for line, entries in found.items() if len(entries) == 1}
    lines = {line: entry for line, entry in lines.items() if entry is not None}
    counts: dict[str, int] = {}
    for flat_key, _ in lines.values():
        counts[flat_key] = counts.get(flat_key, 0) + 1
    return {line: entry for line, entry in lines.items() if counts[entry[0]] == 1}


class _Aliased(Exception):
    """A node met twice while walking a document: an alias."""


def _entry_alone(text: str) -> tuple[str, object] | None:
    """``(key, value)`` where ``text`` alone is a block mapping of one string key to a scalar
    (``key: value``, a comment allowed), else None."""
    loader = LOADER(text)
    try:
        node = loader.get_single_node()
        if not isinstance(node, MappingNode) or node.flow_style or len(node.value) != 1:
            return None
        key_node, value_node = node.value[0]
        if not (isinstance(key_node, ScalarNode) and key_node.tag == STR_TAG):
            return None
        if not isinstance(value_node, ScalarNode):
            return None
        return key_node.value, loader.construct_document(node)[key_node.value]
    except yaml.YAMLError:
        return None
    finally:
        loader.dispose()


def _indentation(line: str) -> str:
    return line[: len(line) - len(line.lstrip(" "))]


class FlatConfigReader:
    """Flat rows of configs read one after another (module docstring); each row equals
    ``flatten(yaml.load(text, Loader=LOADER))`` for a mapping."""

    def __init__(self) -> None:
        self._lines: list[str] | None = None
        self._row: dict = {}
        self._entries: dict[int, tuple[str, str]] = {}

    def read(self, text: str) -> tuple[dict | None, object]:
        """``(row, None)`` for a config that is a YAML mapping, else ``(None, document)``.

        Raises
        ------
        yaml.YAMLError
            If ``text`` is not one YAML document.
        """
        lines = text.split("\n")
        row = self._from_last(lines)
        if row is not None:
            return row, None
        node, document = parse(text)
        if not isinstance(document, dict):
            return None, document
        self._lines, self._row, self._entries = lines, flatten(document), entry_lines(node)
        return dict(self._row), None

    def _from_last(self, lines: list[str]) -> dict | None:
        """The row of ``lines`` from the last config parsed whole, or None where it cannot
        be made so."""
        if self._lines is None or len(lines) != len(self._lines):
            return None
        changes = {}
        for number, (line, last) in enumerate(zip(lines, self._lines, strict=True)):
            if line == last:
                continue
            entry = self._entries.get(number)
            if entry is None or _indentation(line) != _indentation(last):
                return None
            alone = _entry_alone(line.strip(" "))
            flat_key, key = entry
            if alone is None or alone[0] != key:
                return None
            changes[flat_key] = alone[1]
        return {**self._row, **changes}
