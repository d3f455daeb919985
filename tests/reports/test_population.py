"""The study's overall statistics (SPEC 16): the interquartile mean of a known sample, the
probability of improvement with ties, the two-level bootstrap's coverage of a known answer and
its width when the conditions differ."""

import math

import numpy as np
import pytest
from scipy.stats import binom

from prr_experiments.reports.population import iqm, overall_statistics


def test_iqm_of_a_known_sample():
    # 8 values: int(0.25 * 8) = 2 cut at each end, (2 + 3 + 4 + 5) / 4 = 3.5 (outliers of
    # 1000 and -50 do not move it); 10 values cut int(2.5) = 2 at each end: mean of 3..8 = 5.5.
    assert iqm(np.array([6, 1, 1000, 3, 5, 2, 4, -50])) == pytest.approx(3.5)
    assert iqm(np.arange(1.0, 11.0)) == pytest.approx(5.5)


def test_the_typical_ratio_is_exp_of_the_iqm_over_all_pairs_of_all_conditions():
    # Two conditions of unequal size: the IQM is over the 8 pairs pooled, not a mean of the
    # conditions' IQMs.
    first = np.log([0.5, 0.8, 0.9, 1.0, 1.25])
    second = np.log([0.6, 0.7, 2.0])
    stats = overall_statistics([first, second], resamples=999)
    pooled = np.sort(np.concatenate([first, second]))
    assert stats.conditions == 2 and stats.pairs == 8
    assert stats.typical_ratio == pytest.approx(math.exp(pooled[2:6].mean()))
    assert stats.low <= stats.typical_ratio <= stats.high


def test_probability_of_improvement_counts_ties_half_and_skips_undefined_ratios():
    # Ratios 0.5, 1, 1, 2 and an undefined one: (1 + 0.5 + 0.5) / 4 = 0.5; 0.9, 0.8: 2 / 2.
    stats = overall_statistics([np.log([0.5, 1.0, 1.0, 2.0, np.inf]), np.log([0.9, 0.8])])
    assert stats.pairs == 6
    assert stats.p_improvement == pytest.approx((1 + 0.5 + 0.5 + 2) / 6)
    assert 0.0 <= stats.p_low <= stats.p_improvement <= stats.p_high <= 1.0
    identical = overall_statistics([np.zeros(5), np.zeros(3)])
    assert (identical.p_improvement, identical.p_low, identical.p_high) == (0.5, 0.5, 0.5)
    assert (identical.typical_ratio, identical.low, identical.high) == (1.0, 1.0, 1.0)
    assert not identical.differs


def test_no_defined_pair_gives_no_answer():
    stats = overall_statistics([np.array([np.nan]), np.array([])])
    assert (stats.conditions, stats.pairs) == (0, 0)
    assert math.isnan(stats.typical_ratio) and math.isnan(stats.p_improvement)


def test_two_level_interval_covers_the_true_iqm():
    # 200 synthetic studies of 20 conditions x 10 robots: each condition's mean log ratio is
    # drawn around log(0.9) (spread 0.2), each robot's around its condition's (spread 0.15).
    # The log ratio of a random robot in a random condition is normal and centred on log(0.9),
    # so the true IQM of the ratio is 0.9. The 95 % interval must cover it in between the
    # 0.1 % and 99.9 % binomial quantiles of 200 draws at p = 0.95: [179, 198] (89.5 % to 99 %).
    rng = np.random.default_rng(20261215)
    draws, true_ratio = 200, 0.9
    low, high = binom.ppf(0.001, draws, 0.95), binom.ppf(0.999, draws, 0.95)
    covered = 0
    for _ in range(draws):
        means = rng.normal(math.log(true_ratio), 0.2, 20)
        stats = overall_statistics([rng.normal(m, 0.15, 10) for m in means], resamples=1999)
        covered += stats.low <= true_ratio <= stats.high
    assert (low, high) == (179, 198)
    assert low <= covered <= high


@pytest.mark.parametrize("spread, widening", [(0.0, (1.0, 2.0)), (0.3, (5.0, math.inf))])
def test_two_level_interval_widens_when_conditions_differ(spread, widening):
    # The same robots' spread (0.1) in 24 conditions whose means differ by `spread`: resampling
    # the conditions as well widens the interval by the between-condition spread; with the
    # conditions fixed (one level, robots only) the interval ignores it.
    rng = np.random.default_rng(3)
    study = [rng.normal(m, 0.1, 30) for m in rng.normal(0.0, spread, 24)]
    two = overall_statistics(study)
    one = overall_statistics(study, resample_conditions=False)
    ratio_widening = (two.high - two.low) / (one.high - one.low)
    chance_widening = (two.p_high - two.p_low) / (one.p_high - one.p_low)
    assert widening[0] <= ratio_widening < widening[1]
    assert widening[0] <= chance_widening < widening[1]
