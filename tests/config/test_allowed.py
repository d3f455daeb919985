"""The vocabulary of allowed values (prr_experiments.allowed): each spec's words, what it
accepts and returns, and the field checks of the friendly settings."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pytest

from prr_experiments.allowed import (
    Depends,
    Integer,
    Names,
    NotAllowed,
    Number,
    Numbers,
    OneOf,
    check_fields,
    limited,
)


@pytest.mark.parametrize(
    ("spec", "text"),
    [
        (Number(0.0, 10.0, low_open=True, unit="m"), "a number in (0, 10] (m)"),
        (Number(0.0, 1.0, high_open=True), "a number in [0, 1)"),
        (Number(unit="rad"), "a number in (-inf, inf) (rad)"),
        (Number(0.0, 1e12, low_open=True, unit="N s/m"), "a number in (0, 1e+12] (N s/m)"),
        (Number(-1.0, low_open=True), "a number in (-1, inf)"),
    ],
)
def test_number_says_its_interval(spec, text):
    assert spec.text == text


def test_number_shows_a_wrong_kind_as_typed_and_a_wrong_value_as_its_float():
    spec = Number(0.0, 10.0, low_open=True, unit="m")
    assert spec.check("robot.side", 3) == 3.0 and isinstance(spec.check("robot.side", 3), float)
    with pytest.raises(NotAllowed) as typed:
        spec.check("robot.side", "wide")
    assert str(typed.value) == "robot.side = 'wide' is not allowed: a number in (0, 10] (m)"
    with pytest.raises(NotAllowed) as outside:
        spec.check("robot.side", 0)
    assert str(outside.value) == "robot.side = 0.0 is not allowed: a number in (0, 10] (m)"
    for bad in (math.nan, math.inf, True, [1.0]):
        with pytest.raises(NotAllowed):
            spec.check("robot.side", bad)


def test_integer_takes_whole_floats_and_refuses_bools():
    spec = Integer(1, 1000)
    assert spec.check("sim.substeps", 2.0) == 2 and isinstance(spec.check("sim.substeps", 2.0), int)
    assert spec.check("sim.substeps", np.int64(7)) == 7
    with pytest.raises(NotAllowed, match=r"^sim.substeps = 2.5 is not allowed: an integer in"):
        spec.check("sim.substeps", 2.5)
    with pytest.raises(NotAllowed, match=r"^sim.substeps = True is not allowed"):
        spec.check("sim.substeps", True)
    with pytest.raises(NotAllowed) as outside:
        spec.check("sim.substeps", 0)
    assert str(outside.value) == "sim.substeps = 0 is not allowed: an integer in [1, 1000]"
    assert "an integer in [0, 5] (per revolution)" in Integer(0, 5, "per revolution").text


def test_one_of_lists_the_options():
    with pytest.raises(NotAllowed) as error:
        OneOf(("rk4", "scipy")).check("sim.integrator", "euler")
    assert str(error.value) == "sim.integrator = 'euler' is not allowed; allowed: ['rk4', 'scipy']"


def test_numbers_check_shape_finiteness_and_each_entry():
    pose = Numbers((3,), "numbers (m, m, rad)")
    assert pose.check("k", [1, 2.5, 0]) == (1.0, 2.5, 0.0)
    assert pose.check("k", (1.0, 2.0, 3.0)) == (1.0, 2.0, 3.0)
    assert pose.check("k", np.array([1.0, 2.0, 3.0])) == (1.0, 2.0, 3.0)
    for bad in ([0.5, 0.01], [1, 2, math.nan], "abc", [1, 2, "x"], 3.0):
        with pytest.raises(NotAllowed, match="is not allowed: a list of 3 finite numbers"):
            pose.check("k", bad)
    layout = Numbers((3, 2), "numbers (m)")
    assert layout.check("k", [[0, 1], [2, 3], [4, 5]]) == ((0.0, 1.0), (2.0, 3.0), (4.0, 5.0))
    with pytest.raises(NotAllowed, match=r"a list of 3 lists of 2 finite numbers \(m\)$"):
        layout.check("k", [[0, 1], [2, 3]])
    ragged = Numbers((3, None), "amplitudes")
    assert ragged.text == "a list of 3 lists of finite amplitudes (all of one length)"
    with pytest.raises(NotAllowed):
        ragged.check("k", [[1, 2], [3], [4, 5]])
    bounded = Numbers((3,), each=Number(-1.0, low_open=True), each_text="three numbers > -1")
    with pytest.raises(NotAllowed) as error:
        bounded.check("actuator.g", [-1, 0, 0])
    assert str(error.value) == "actuator.g = [-1, 0, 0] is not allowed: three numbers > -1"


def test_names_need_at_least_one_known_name():
    spec = Names(("a", "b"))
    assert spec.check("k", ["b"]) == ("b",)
    with pytest.raises(NotAllowed, match=r"a non-empty list of names from \['a', 'b'\]"):
        spec.check("k", [])
    with pytest.raises(NotAllowed, match=r"^k = \['a', 'c'\] is not allowed: unknown \['c'\]"):
        spec.check("k", ("a", "c"))


@dataclass(frozen=True)
class _Settings:
    count: int = limited(2, Integer(1, 10))
    limit: float | None = limited(None, Number(0.0, 1.0))
    gains: tuple = limited((1.0, 1.0), Depends(lambda values: Numbers((values["count"],))))

    def __post_init__(self) -> None:
        check_fields(self, "demo")


def test_check_fields_uses_each_fields_spec_in_order():
    assert _Settings(limit=None).limit is None  # its default is None: None passes
    with pytest.raises(NotAllowed, match=r"^demo.count = 0 is not allowed"):
        _Settings(count=0, limit=5.0)  # the first field in declaration order
    with pytest.raises(NotAllowed, match=r"^demo.limit = 5.0 is not allowed: a number in \[0, 1\]"):
        _Settings(limit=5.0)
    # A spec that depends on another field sees that field's value.
    assert _Settings(count=3, gains=(1.0, 2.0, 3.0)).gains == (1.0, 2.0, 3.0)
    with pytest.raises(NotAllowed, match=r"^demo.gains = \[1.0, 2.0\] is not allowed: a list of 3"):
        _Settings(count=3, gains=(1.0, 2.0))
