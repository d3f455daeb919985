"""Search ranges of the tuned gains and the edge-of-range flag the sweep report prints."""

import math

import numpy as np
import pytest

from prr_experiments.control.sampled_limit import TUNING_MARGIN, gamma_limit
from prr_experiments.tuning.search_spaces import (
    EDGE_FACTOR,
    SAMPLING_ORDER,
    SEARCH_SPACES,
    SampledDataBound,
    edge_of_range,
    edges,
    suggest_gains,
    velocity_ratio,
    worst_velocity_ratio,
)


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


@pytest.mark.parametrize("controller", sorted(SEARCH_SPACES))
@pytest.mark.parametrize("period", [1e-4, 4e-4, 2.5e-5])
def test_bounded_gains_stay_within_the_sampled_data_limit(controller, period):
    """Every gain drawn anywhere in its capped range, even at the caps themselves, keeps the
    velocity ratio within the tuning margin: no trial is spent on gains that diverge."""
    rng = np.random.default_rng(0)
    mass = 22.5

    def anywhere(name, low, high):
        assert low <= high, name
        return math.exp(rng.uniform(math.log(low), math.log(high)))

    for suggest in (anywhere, lambda name, low, high: high):
        for _ in range(200):
            gains = suggest_gains(controller, suggest, [SampledDataBound(period, mass)])
            assert list(gains) == list(SEARCH_SPACES[controller])
            for name, value in gains.items():
                low, high = SEARCH_SPACES[controller][name]
                assert low <= value <= high * (1 + 1e-12), name
            assert velocity_ratio(controller, gains, period, mass) <= TUNING_MARGIN * (1 + 1e-9)


def test_the_bound_caps_gamma_as_k_e_grows():
    # Issue 16: at 10 kHz on the 22.5 kg mode, Gamma's cap falls as 1 / K_e.
    caps = {}
    for k_e in (1e4, 1e6, 1e8):
        fixed = {"Lambda": 0.04, "K_C": 1.0, "K_r": 18.0, "K_e": k_e}
        seen = {}

        def record(name, low, high, fixed=fixed, seen=seen):
            seen[name] = high
            return fixed.get(name, low)

        suggest_gains("as", record, [SampledDataBound(1e-4, 22.5)])
        caps[k_e] = seen["Gamma"]
    assert caps[1e4] == SEARCH_SPACES["as"]["Gamma"][1]  # far from the limit: the range's own
    assert caps[1e6] == pytest.approx(gamma_limit(18.0, 1e6, 0.04, 1.0, 1e-4, 22.5, 0.9), rel=1e-9)
    assert caps[1e8] == pytest.approx(caps[1e6] / 100, rel=0.01)


def test_without_a_bound_the_ranges_are_the_search_spaces():
    seen = {}
    suggest_gains("as", lambda name, low, high: seen.setdefault(name, (low, high))[0])
    assert seen == SEARCH_SPACES["as"]


@pytest.mark.parametrize("controller", sorted(SEARCH_SPACES))
def test_with_several_conditions_each_cap_is_the_tightest_conditions(controller):
    """Conditions at other rates and masses: each gain's cap is the smallest of the caps each
    condition alone would give (the same earlier draws), and the gains drawn at the last cap
    are at the margin on the condition that bites (plain adaptive's last gain, K_e, is not in
    its velocity gain: uncapped) and within it on every other."""
    bounds = [
        SampledDataBound(1e-4, 22.5),
        SampledDataBound(4e-4, 40.0),
        SampledDataBound(2e-4, 5.0),
    ]
    last = SAMPLING_ORDER[controller][-1]
    # Every gain but the last at these values (below every cap: the same draws whatever the
    # conditions), the last at its cap.
    fixed = {"Lambda": 10.0, "K_C": 1.0, "K_r": 1e3, "K_e": 1e5, "K_p": 3e6}

    def draw(chosen):
        caps = {}

        def suggest(name, low, high):
            caps[name] = high
            if name == last:
                return high
            assert fixed[name] <= high, name
            return fixed[name]

        return suggest_gains(controller, suggest, chosen), caps

    gains, caps = draw(bounds)
    alone = [draw([bound])[1] for bound in bounds]
    for name in SAMPLING_ORDER[controller]:
        assert caps[name] == pytest.approx(min(cap[name] for cap in alone), rel=1e-9), name
    ratios = [velocity_ratio(controller, gains, *bound) for bound in bounds]
    assert worst_velocity_ratio(controller, gains, bounds) == max(ratios)
    if controller == "adaptive":
        assert caps[last] == SEARCH_SPACES[controller][last][1]
        assert max(ratios) <= TUNING_MARGIN
    else:
        assert caps[last] < SEARCH_SPACES[controller][last][1]
        assert max(ratios) == pytest.approx(TUNING_MARGIN, rel=1e-9)


def test_edges_lists_only_the_gains_near_a_bound():
    low, high = SEARCH_SPACES["pd"]["K_p"]
    assert edges("pd", {"K_p": low, "K_d": 1e3}) == {"K_p": "low"}
    assert edges("pd", {"K_p": high, "K_d": SEARCH_SPACES["pd"]["K_d"][1]}) == {
        "K_p": "high",
        "K_d": "high",
    }
    assert edges("pd", {"K_p": 1e6, "K_d": 1e3}) == {}
