"""Search ranges of the tuned gains and the edge-of-range flag the sweep report prints."""

import pytest

from prr_experiments.config.groups.controller import GROUP
from prr_experiments.tuning.search_spaces import (
    EDGE_FACTOR,
    SAMPLING_ORDER,
    SEARCH_SPACES,
    edge_of_range,
    edges,
)


def test_every_registered_controller_has_a_search_space_and_sampling_order():
    """``prr-tune --controller`` offers the search spaces' keys: every option of the
    controller group, each law and its diagonal partner, and nothing else; each space is
    sampled in an order of exactly its gains, and a partner searches its law's gains."""
    assert set(SEARCH_SPACES) == set(GROUP.options)
    for controller, space in SEARCH_SPACES.items():
        assert sorted(SAMPLING_ORDER[controller]) == sorted(space), controller
    for controller in SEARCH_SPACES:
        if controller.endswith("_diagonal"):
            assert SEARCH_SPACES[controller] == SEARCH_SPACES[controller.removesuffix("_diagonal")]
    assert SEARCH_SPACES["adaptive_matched"] == SEARCH_SPACES["as"]
    assert set(SEARCH_SPACES["cross_coupled"]) == set(SEARCH_SPACES["adaptive"]) | {"beta"}
    assert set(SEARCH_SPACES["contouring"]) == set(SEARCH_SPACES["adaptive"]) | {"K_c", "K_cd"}


def test_ranges_are_positive_and_ordered():
    # prr-tune samples them log-uniformly: both bounds must be positive and low < high.
    for controller, gains in SEARCH_SPACES.items():
        for gain, (low, high) in gains.items():
            assert 0 < low < high, (controller, gain)


@pytest.mark.parametrize(
    ("fraction_of_span", "expected"),
    [(0.0, "low"), (0.01, "low"), (0.5, None), (0.99, "high"), (1.0, "high")],
)
def test_edge_is_within_the_factor_of_a_bound(fraction_of_span, expected):
    # Gamma spans 1e-5 to 10 (6 decades); 1.25 is about 0.097 decade, 1.6 % of that span.
    low, high = SEARCH_SPACES["as"]["Gamma"]
    value = low * (high / low) ** fraction_of_span
    assert edge_of_range("as", "Gamma", value) == expected


def test_edge_bounds_are_exclusive_at_the_factor():
    low, high = SEARCH_SPACES["pd"]["K_p"]
    assert edge_of_range("pd", "K_p", EDGE_FACTOR * low * 1.001) is None
    assert edge_of_range("pd", "K_p", EDGE_FACTOR * low * 0.999) == "low"
    assert edge_of_range("pd", "K_p", high / EDGE_FACTOR * 0.999) is None
    assert edge_of_range("pd", "K_p", high / EDGE_FACTOR * 1.001) == "high"


def test_a_gain_without_a_range_is_never_at_an_edge():
    assert edge_of_range("pd", "Gamma", 1e-12) is None
    assert edge_of_range("unknown", "K_p", 1e30) is None


def test_edges_lists_only_the_gains_near_a_bound():
    low, high = SEARCH_SPACES["pd"]["K_p"]
    assert edges("pd", {"K_p": low, "K_d": 1e3}) == {"K_p": "low"}
    assert edges("pd", {"K_p": high, "K_d": SEARCH_SPACES["pd"]["K_d"][1]}) == {
        "K_p": "high",
        "K_d": "high",
    }
    assert edges("pd", {"K_p": 1e6, "K_d": 1e3}) == {}
