"""Exact equality of two OmegaConf configs: node types, metadata (types, flags, keys), key
order, and every leaf's value and Python type (``1``, ``1.0`` and ``True`` differ)."""

from __future__ import annotations

from omegaconf import Container, Node


def _leaf(value) -> str:
    # repr: NaN equals NaN, and 1, 1.0 and True differ.
    return f"{type(value).__name__}:{value!r}"


def config_differences(a: Node, b: Node, path: str = "<root>", limit: int = 20) -> list[str]:
    """Where ``a`` and ``b`` differ (at most ``limit`` places); empty if they are the same."""
    found: list[str] = []
    _walk(a, b, path, found, limit)
    return found


def _walk(a: Node, b: Node, path: str, found: list[str], limit: int) -> None:
    if len(found) >= limit:
        return
    if type(a) is not type(b):
        found.append(f"{path}: node {type(a).__name__} != {type(b).__name__}")
        return
    meta_a, meta_b = vars(a._metadata), vars(b._metadata)
    for name in sorted(meta_a.keys() | meta_b.keys()):
        if meta_a.get(name) != meta_b.get(name):
            found.append(f"{path}: {name} {meta_a.get(name)!r} != {meta_b.get(name)!r}")
    if not isinstance(a, Container):
        if _leaf(a._value()) != _leaf(b._value()):
            found.append(f"{path}: {_leaf(a._value())} != {_leaf(b._value())}")
        return
    content_a, content_b = a.__dict__["_content"], b.__dict__["_content"]
    if isinstance(content_a, dict) and isinstance(content_b, dict):
        if list(content_a) != list(content_b):
            found.append(f"{path}: keys {list(content_a)} != {list(content_b)}")
        for key in content_a:
            if key in content_b:
                _walk(content_a[key], content_b[key], f"{path}.{key}", found, limit)
    elif isinstance(content_a, list) and isinstance(content_b, list):
        if len(content_a) != len(content_b):
            found.append(f"{path}: {len(content_a)} items != {len(content_b)}")
        for index, (item_a, item_b) in enumerate(zip(content_a, content_b, strict=False)):
            _walk(item_a, item_b, f"{path}[{index}]", found, limit)
    elif _leaf(content_a) != _leaf(content_b):
        found.append(f"{path}: {_leaf(content_a)} != {_leaf(content_b)}")
