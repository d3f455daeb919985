"""A job's config read from the one read before it is what the whole parse gives,
``flatten(yaml.load(text, Loader=LOADER))`` (libyaml's safe loader, which the report read every
config with before), exactly: for a real job's config with any of its lines changed (values of
every YAML kind, multi-line and quoted strings, keys, indentation, lines of arbitrary text),
read one after another; and a value sweep's configs are read with one whole parse."""

from __future__ import annotations

import math

import pytest
import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from omegaconf import OmegaConf

from prr_experiments.experiment import load_config
from prr_experiments.reports import config_rows
from prr_experiments.reports.config_rows import FlatConfigReader, flatten


@pytest.fixture(scope="module")
def config_lines() -> list[str]:
    """A paper run's ``.hydra/config.yaml``, as its lines."""
    return OmegaConf.to_yaml(load_config([])).split("\n")


def _same(row: dict, expected: dict) -> bool:
    """Equal rows, NaN equal to NaN, and every value of the same type (1 is not 1.0 or True)."""
    if list(row) != list(expected):
        return False
    for key, value in expected.items():
        other = row[key]
        if type(other) is not type(value):
            return False
        if isinstance(value, float) and math.isnan(value):
            if not math.isnan(other):
                return False
        elif other != value:
            return False
    return True


def _expected(text: str):
    """What reading ``text`` must give: ("row", flat row), ("other", document) or ("error",).
    The report's loader, libyaml's, is the reference: it takes some text PyYAML's own parser
    refuses (a line ``|#``: a block scalar to libyaml)."""
    try:
        document = yaml.load(text, Loader=config_rows.LOADER)
    except yaml.YAMLError:
        return ("error",)
    if isinstance(document, dict):
        return ("row", flatten(document))
    return ("other", document)


VALUES = st.one_of(
    st.none(),
    st.booleans(),
    st.integers(-(10**20), 10**20),
    st.floats(allow_nan=True, allow_infinity=True),
    st.text(max_size=12),
    st.lists(st.integers(0, 3), max_size=2),
    st.dictionaries(st.sampled_from("ab"), st.integers(0, 3), max_size=2),
)
ODD_TEXT = st.text(alphabet=" :-#[]{}'\"|>&*!,?%@`abc01.\\", max_size=16)


@st.composite
def edited(draw, lines: list[str]) -> str:
    """``lines`` with a few lines changed: a mapping entry's value replaced (as PyYAML
    writes it, one line or several), its key or indentation changed, or any line replaced
    by arbitrary text."""
    lines = list(lines)
    for _ in range(draw(st.integers(1, 3))):
        number = draw(st.integers(0, len(lines) - 1))
        line = lines[number]
        indent = line[: len(line) - len(line.lstrip(" "))]
        key = line.strip().split(":")[0]
        kind = draw(st.sampled_from(["value", "value", "value", "key", "indent", "text"]))
        if kind == "value" and key and not key.startswith("-"):
            rendered = yaml.safe_dump({key: draw(VALUES)}, default_flow_style=None)
            lines[number] = indent + rendered.rstrip("\n").replace("\n", "\n" + indent)
        elif kind == "key":
            lines[number] = indent + draw(st.sampled_from(["x", "name", "'a'", "1"])) + ": 1"
        elif kind == "indent":
            lines[number] = " " + line
        else:
            lines[number] = draw(ODD_TEXT)
    return "\n".join(lines)


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_each_config_read_after_another_is_pyyamls(config_lines, data):
    reader = FlatConfigReader()
    texts = [
        data.draw(st.one_of(st.just("\n".join(config_lines)), edited(config_lines)))
        for _ in range(4)
    ]
    for text in texts:
        expected = _expected(text)
        if expected[0] == "error":
            with pytest.raises(yaml.YAMLError):
                reader.read(text)
            continue
        row, document = reader.read(text)
        if expected[0] == "row":
            assert document is None and _same(row, expected[1]), text
        else:
            assert row is None and document == expected[1]


def test_a_value_sweeps_configs_are_parsed_whole_once(config_lines, monkeypatch):
    whole = []
    parse = config_rows.parse
    monkeypatch.setattr(config_rows, "parse", lambda text: whole.append(text) or parse(text))
    gain = next(i for i, line in enumerate(config_lines) if line.startswith("  K_r: "))
    reader = FlatConfigReader()
    for value in ("10.0", "10.05", "1.0e-05", "'ten'", "null"):
        lines = list(config_lines)
        lines[gain] = f"  K_r: {value}"
        row, _ = reader.read("\n".join(lines))
        assert row["controller.K_r"] == yaml.safe_load(value)
    assert len(whole) == 1


def test_a_line_holding_two_entries_or_a_flow_mapping_is_never_taken_alone():
    text = "a:\n  b: {c: 1, d: 2}\n  e: [1, 2]\nf: 1\n"
    lines = config_rows.entry_lines(config_rows.parse(text)[0])
    assert lines == {3: ("f", "f")}
    reader = FlatConfigReader()
    reader.read(text)
    # The flow mapping's line changed: parsed whole.
    assert reader.read(text.replace("c: 1", "c: 5"))[0] == {
        "a.b.c": 5,
        "a.b.d": 2,
        "a.e": "[1, 2]",
        "f": 1,
    }


def test_a_config_with_an_alias_is_parsed_whole_every_time():
    reader = FlatConfigReader()
    reader.read("a: &x 1\nb: *x\nc: 1\n")
    assert reader.read("a: &x 2\nb: *x\nc: 1\n")[0] == {"a": 2, "b": 2, "c": 1}
    assert config_rows.entry_lines(config_rows.parse("a: &x 1\nb: *x\n")[0]) == {}
