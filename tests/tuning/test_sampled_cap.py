"""The sampled-data cap of ``prr-tune`` (``tuning/sampled_cap.py``): every trial within the
tuning margin of the numerical limit of its law, and today's analytic cap where the two
apply (decoupled legs of one mass)."""

import math
from functools import cache

import numpy as np
import pytest
from omegaconf import OmegaConf

from prr_experiments.control.linear_feedback import OperatingPoint
from prr_experiments.control.sampled_limit import (
    TUNING_MARGIN,
    gamma_limit,
    velocity_gain,
    zoh_ratios,
)
from prr_experiments.experiment import load_config
from prr_experiments.tuning.sampled_cap import (
    ConditionBound,
    condition_bound,
    distinct,
    suggest_gains,
    trial_ratio,
)
from prr_experiments.tuning.search_spaces import SAMPLING_ORDER, SEARCH_SPACES

MASS = 22.5
#: The laws whose cap issue 22 computed analytically (the velocity ratio on one leg).
ANALYTIC = ("adaptive", "adaptive_matched", "as", "pd")


@cache
def _settings(controller: str) -> dict:
    """The controller's keys as ``controller=<name>`` composes them."""
    settings = OmegaConf.to_container(load_config([f"controller={controller}"]).controller)
    settings.pop("name")
    return settings


def _decoupled(period: float, mass: float = MASS, rate=(1.0, 0.0, 0.0)) -> OperatingPoint:
    """Legs of one mass, not coupled: the analytic limit's setting."""
    inertia = mass * np.eye(3)
    return OperatingPoint(period, np.zeros(3), np.asarray(rate), np.eye(3), inertia, inertia)


def _bound(controller: str, period: float, mass: float = MASS) -> ConditionBound:
    return ConditionBound(_settings(controller), _decoupled(period, mass))


def _analytic_ratio(controller: str, gains: dict, period: float, mass: float) -> float:
    """Issue 22's cap: the velocity ratio ``(K_v / m + Lambda) T / 2`` of the one-leg limit
    (the matched controller's ``K_r'`` is A-S's velocity gain, its ``Lambda' K_r'`` is
    ``K_r Lambda``)."""
    if controller == "pd":
        return zoh_ratios(gains["K_d"], gains["K_p"], 0.0, period, mass)[0]
    gamma = gains.get("Gamma", 0.0)
    sync = gains.get("K_C", 1.0)
    damping = velocity_gain(gains["K_r"], gains["K_e"], gamma, gains["Lambda"], sync)
    lam = gains["Lambda"]
    if controller == "adaptive_matched":
        lam = gains["K_r"] * lam / damping
    return zoh_ratios(damping, 0.0, lam, period, mass)[0]


@pytest.mark.parametrize("controller", ANALYTIC)
@pytest.mark.parametrize("period", [1e-4, 4e-4, 2.5e-5])
def test_on_decoupled_legs_every_cap_is_the_analytic_one(controller, period):
    """Each gain's cap, given the gains drawn before it, is issue 22's analytic cap to 1e-9,
    and so the numerical ratio of the drawn gains is the analytic velocity ratio."""
    rng = np.random.default_rng(0)
    bound = _bound(controller, period)
    for _ in range(30):
        drawn = {}

        def suggest(name, low, high, drawn=drawn):
            space = SEARCH_SPACES[controller]
            trial = {gain: limits[0] for gain, limits in space.items()} | drawn

            def excess(log_value):
                ratio = _analytic_ratio(
                    controller, trial | {name: math.exp(log_value)}, period, MASS
                )
                return ratio - TUNING_MARGIN

            top_low, top_high = space[name]
            if excess(math.log(top_high)) <= 0:
                expected = top_high
            elif excess(math.log(top_low)) > 0:
                expected = top_low
            else:
                expected = math.exp(_root(excess, math.log(top_low), math.log(top_high)))
            assert high == pytest.approx(expected, rel=1e-9), name
            drawn[name] = math.exp(rng.uniform(math.log(low), math.log(high)))
            return drawn[name]

        gains = suggest_gains(controller, suggest, [bound])
        analytic = _analytic_ratio(controller, gains, period, MASS)
        assert trial_ratio(controller, gains, [bound]) == pytest.approx(analytic, rel=1e-9)


def _root(function, low, high):
    """Bisection (the test's own, independent of the cap's root finder)."""
    for _ in range(200):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if function(middle) <= 0 else (low, middle)
    return low


@pytest.mark.parametrize("controller", sorted(SEARCH_SPACES))
def test_bounded_gains_stay_within_the_margin_of_the_numerical_limit(robot, controller):
    """Gains drawn anywhere in their capped ranges, and at the caps themselves, keep the
    limit ratio within the margin on every condition (the robot's worst pose on the paper's
    move at two rates, and decoupled legs at a third)."""
    from prr_experiments import trajectories as tr
    from prr_experiments.control.sampled_stability import operating_points
    from prr_experiments.sim import reference_samples, sample_times

    references = reference_samples(tr.paper(), sample_times(1.0, 50.0))
    settings = _settings(controller)
    bounds = [
        condition_bound(controller, settings, operating_points(robot, robot, references, period))
        for period in (1e-4, 4e-4)
    ] + [_bound(controller, 2.5e-5)]
    rng = np.random.default_rng(0)

    def anywhere(name, low, high):
        assert low <= high, name
        return math.exp(rng.uniform(math.log(low), math.log(high)))

    for suggest in (anywhere, lambda name, low, high: high):
        for _ in range(25):
            gains = suggest_gains(controller, suggest, bounds)
            assert list(gains) == list(SEARCH_SPACES[controller])
            for name, value in gains.items():
                low, high = SEARCH_SPACES[controller][name]
                assert low <= value <= high * (1 + 1e-12), name
            assert trial_ratio(controller, gains, bounds) <= TUNING_MARGIN * (1 + 1e-9)


def test_the_bound_caps_gamma_as_k_e_grows():
    # Issue 16: at 10 kHz on the 22.5 kg mode, Gamma's cap falls as 1 / K_e.
    caps = {}
    for k_e in (1e4, 1e6, 1e8):
        fixed = {"Lambda": 0.04, "K_C": 1.0, "K_r": 18.0, "K_e": k_e}
        seen = {}

        def record(name, low, high, fixed=fixed, seen=seen):
            seen[name] = high
            return fixed.get(name, low)

        suggest_gains("as", record, [_bound("as", 1e-4)])
        caps[k_e] = seen["Gamma"]
    assert caps[1e4] == SEARCH_SPACES["as"]["Gamma"][1]  # far from the limit: the range's own
    assert caps[1e6] == pytest.approx(gamma_limit(18.0, 1e6, 0.04, 1.0, 1e-4, MASS, 0.9), rel=1e-9)
    assert caps[1e8] == pytest.approx(caps[1e6] / 100, rel=0.01)


def test_without_a_bound_the_ranges_are_the_search_spaces():
    seen = {}
    suggest_gains("as", lambda name, low, high: seen.setdefault(name, (low, high))[0])
    assert seen == SEARCH_SPACES["as"]


@pytest.mark.parametrize("controller", ANALYTIC)
def test_with_several_conditions_each_cap_is_the_tightest_conditions(controller):
    """Conditions at other rates and masses: each gain's cap is the smallest of the caps each
    condition alone would give (the same earlier draws), and the gains drawn at the last cap
    are at the margin on the condition that bites (plain adaptive's last gain, K_e, is not in
    its velocity gain: uncapped) and within it on every other."""
    bounds = [_bound(controller, 1e-4, 22.5), _bound(controller, 4e-4, 40.0)]
    bounds.append(_bound(controller, 2e-4, 5.0))
    last = SAMPLING_ORDER[controller][-1]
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
    ratios = [trial_ratio(controller, gains, [bound]) for bound in bounds]
    assert trial_ratio(controller, gains, bounds) == max(ratios)
    if controller == "adaptive":
        assert caps[last] == SEARCH_SPACES[controller][last][1]
        assert max(ratios) <= TUNING_MARGIN
    else:
        assert caps[last] < SEARCH_SPACES[controller][last][1]
        assert max(ratios) == pytest.approx(TUNING_MARGIN, rel=1e-9)


def test_conditions_alike_in_what_caps_the_gains_are_one_bound():
    one, other = _bound("pd", 1e-4), _bound("pd", 2e-4)
    assert distinct([one, ConditionBound(dict(one.settings), _decoupled(1e-4)), other]) == [
        one,
        other,
    ]


def test_a_controller_without_a_linearization_is_refused_by_name():
    with pytest.raises(ValueError, match=r"controller = 'mine' has no linearized feedback"):
        condition_bound("mine", {}, [_decoupled(1e-4)])


def test_contouring_is_tuned_on_the_base_its_space_holds():
    from prr_experiments.tuning.composition import compose_conditions
    from prr_experiments.tuning.conditions import ConditionError

    with pytest.raises(ConditionError, match=r"controller.base = 'pd' is not allowed for tuning"):
        compose_conditions("contouring", [["controller.base=pd"]])
