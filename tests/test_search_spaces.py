"""Search ranges of the tuned gains and the edge-of-range flag the sweep report prints."""

import pytest

from prr_experiments.search_spaces import EDGE_FACTOR, SEARCH_SPACES, edge_of_range


def test_ranges_are_positive_and_ordered():
    # prr-tune samples them log-uniformly: both bounds must be positive and low < high.
    for controller, gains in SEARCH_SPACES.items():
        for gain, (low, high) in gains.items():
            assert 0 < low < high, (controller, gain)


@pytest.mark.parametrize(
    ("fraction_of_span", "expected"),
    [(0.0, "low"), (0.02, "low"), (0.5, None), (0.98, "high"), (1.0, "high")],
)
def test_edge_is_within_the_factor_of_a_bound(fraction_of_span, expected):
    # Gamma spans 1e-3 to 10 (4 decades); 1.25 is about 0.024 decade, 0.6 % of that span.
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
