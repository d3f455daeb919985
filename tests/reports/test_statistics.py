import math

import numpy as np
import pandas as pd
import pytest
from scipy.stats import binom

from prr_experiments.reports.analysis import matched_summary
from prr_experiments.reports.pairing import MISSING, PairingError, pair_replicates, paired_ratio
from prr_experiments.reports.statistics import (
    SUMMARY_COLUMNS,
    bootstrap_interval,
    probability_of_improvement,
    ratio_statistics,
    ratio_summary,
    surviving_fraction,
    wilson_interval,
)

CONDITION = ["cfg.disturbance.name"]


def test_a_known_median_ratio_lands_in_its_interval_at_the_stated_rate():
    # 400 synthetic studies of 25 pairs whose true median ratio is 0.8 (log-normal noise on
    # both the common error level and the ratio). The 95 % interval must cover 0.8 in
    # between the 0.1 % and 99.9 % binomial quantiles of 400 draws at p = 0.95: [365, 392]
    # (a coverage of 0.9125 to 0.98).
    rng = np.random.default_rng(20261214)
    draws, n, true_ratio = 400, 25, 0.8
    low, high = binom.ppf(0.001, draws, 0.95), binom.ppf(0.999, draws, 0.95)
    covered = 0
    for _ in range(draws):
        b = rng.lognormal(0.0, 0.5, n)
        a = b * rng.lognormal(math.log(true_ratio), 0.3, n)
        stats = ratio_statistics(a, b)
        covered += stats.ci_low <= true_ratio <= stats.ci_high
    assert (low, high) == (365, 392)
    assert low <= covered <= high


def test_iqm_and_probability_of_improvement_by_hand():
    # Ratios 0.5, 0.7, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0: the IQM drops the two lowest and the two
    # highest, (0.8 + 0.9 + 1.0 + 1.2) / 4 = 0.975; four ratios are below 1 and one ties:
    # P = (4 + 0.5) / 8 = 0.5625; the median is (0.9 + 1.0) / 2 = 0.95.
    ratios = np.array([0.9, 2.0, 0.5, 1.0, 1.2, 0.7, 1.5, 0.8])
    b = np.array([1.0, 2.0, 4.0, 3.0, 5.0, 10.0, 2.0, 0.5])
    stats = ratio_statistics(ratios * b, -b)  # magnitudes are compared: the sign is dropped
    assert stats.n == 8
    assert stats.iqm_ratio == pytest.approx(0.975)
    assert stats.p_improvement == pytest.approx(0.5625)
    assert stats.median_ratio == pytest.approx(0.95)
    assert stats.ci_low < 0.95 < stats.ci_high and not stats.differs
    assert probability_of_improvement(np.ones(4)) == 0.5


def test_wilson_interval_known_values():
    # 8 of 10 at 95 %: (0.4902, 0.9433) (Wilson 1927; e.g. Agresti and Coull 1998, table 1).
    low, high = wilson_interval(8, 10)
    assert (round(low, 4), round(high, 4)) == (0.4902, 0.9433)
    # All 20 improve: the interval is not the point 1.
    low, high = wilson_interval(20, 20)
    assert high == 1.0 and low == pytest.approx(0.8389, abs=1e-4)


def test_a_clear_improvement_differs_and_is_reproducible():
    rng = np.random.default_rng(3)
    b = rng.lognormal(0.0, 0.5, 30)
    a = 0.5 * b * rng.lognormal(0.0, 0.1, 30)
    stats = ratio_statistics(a, b)
    assert stats.ci_high < 1.0 and stats.differs
    assert stats.p_improvement == 1.0 and stats.p_ci_low < 1.0
    assert ratio_statistics(a, b) == stats  # fixed seed: the same interval every time


@pytest.mark.parametrize(
    ("a", "b", "reason"),
    [
        ([], [], "no pairs"),
        ([1.0], [2.0], "one pair: no interval"),
        ([1.0, 2.0], [0.0, 1.0], "1 of 2 pairs have a zero metric for B"),
        ([1.0, math.nan], [1.0, 1.0], "1 of 2 pairs have a metric that is not finite"),
        ([2.0, 4.0, 6.0], [1.0, 2.0, 3.0], "all 3 ratios equal 2: no spread to resample"),
    ],
)
def test_degenerate_inputs_give_nan_and_a_reason(a, b, reason):
    stats = ratio_statistics(np.array(a), np.array(b))
    assert stats.reason.startswith(reason)
    assert math.isnan(stats.ci_low) and math.isnan(stats.ci_high) and not stats.differs
    if reason.startswith(("one pair", "all 3")):
        # The ratio itself is known; only its interval is not.
        assert stats.median_ratio == a[0] / b[0] == stats.iqm_ratio
    else:
        assert math.isnan(stats.median_ratio)


def test_mismatched_arrays_are_refused():
    with pytest.raises(ValueError, match=r"same length \(pairs\), not shapes \(2,\) and \(3,\)"):
        ratio_statistics(np.ones(2), np.ones(3))
    with pytest.raises(ValueError, match=r"the pairs lack the columns \[.err_a.\]"):
        ratio_summary(pd.DataFrame({"err_b": [1.0]}), "err", [])


def _rows(rng):
    """Two controllers on three conditions x four replicates, shuffled; the metric encodes
    the key so that a wrong partner shows: A = 10 * condition + replicate, B = A + 1000."""
    rows = []
    for controller, offset in (("as", 0), ("pd", 1000)):
        for condition in range(3):
            for replicate in range(4):
                rows.append(
                    {
                        "cfg.controller.name": controller,
                        "cfg.disturbance.name": f"c{condition}",
                        "replicate": replicate,
                        "sensor_seed": 7 + replicate,
                        "status": "completed",
                        "reason": "",
                        "run_dir": f"runs/{controller}-{condition}",
                        "err": 10.0 * condition + replicate + offset,
                    }
                )
    frame = pd.DataFrame(rows)
    return frame.iloc[rng.permutation(len(frame))].reset_index(drop=True)


def _pair(rows):
    return pair_replicates(
        rows,
        rows["cfg.controller.name"] == "as",
        rows["cfg.controller.name"] == "pd",
        CONDITION,
        ["err"],
    )


def test_pairing_matches_the_right_partner():
    paired = _pair(_rows(np.random.default_rng(0)))
    pairs = paired.pairs
    assert len(pairs) == 12 and paired.excluded.empty
    assert (pairs["err_b"] - pairs["err_a"] == 1000).all()
    condition = pairs["cfg.disturbance.name"].str[1].astype(int)
    assert (pairs["err_a"] == 10 * condition + pairs["replicate"]).all()
    assert (pairs["run_a"] == "runs/as-" + condition.astype(str)).all()
    assert (pairs["run_b"] == "runs/pd-" + condition.astype(str)).all()


def test_a_row_without_a_partner_is_an_excluded_pair_with_its_reason():
    rows = _rows(np.random.default_rng(1))
    gone = (
        (rows["cfg.controller.name"] == "pd")
        & (rows["cfg.disturbance.name"] == "c2")
        & (rows["replicate"] == 3)
    )
    paired = _pair(rows.drop(rows.index[gone]))
    complete = _pair(rows)
    assert len(paired.pairs) == len(complete.pairs) - 1
    [excluded] = paired.excluded.to_dict("records")
    assert excluded["cfg.disturbance.name"] == "c2" and excluded["replicate"] == 3
    assert (excluded["status_a"], excluded["status_b"]) == ("completed", MISSING)
    assert excluded["reason"].startswith("B missing")


def test_pairing_refuses_duplicated_and_unseeded_rows():
    rows = _rows(np.random.default_rng(1))
    twice = pd.concat([rows, rows.iloc[[0]]], ignore_index=True)
    with pytest.raises(PairingError, match="has 2 rows sharing a key"):
        _pair(twice)
    reseeded = rows.copy()
    reseeded.loc[reseeded["cfg.controller.name"] == "pd", "sensor_seed"] += 1
    with pytest.raises(PairingError, match="sensor_seed differs within a pair"):
        _pair(reseeded)
    with pytest.raises(PairingError, match=r"lack the columns \['cfg\.payload\.name'\]"):
        pair_replicates(rows, rows.index < 0, rows.index < 0, ["cfg.payload.name"], ["err"])


def test_failed_replicates_are_excluded_with_their_reason():
    rows = _rows(np.random.default_rng(2))
    failed = (rows["cfg.controller.name"] == "pd") & (rows["cfg.disturbance.name"] == "c1")
    failed &= rows["replicate"] == 2
    rows.loc[failed, ["status", "reason"]] = ["diverged", "leg 2 left its stroke"]
    paired = _pair(rows)
    assert len(paired.pairs) == 11
    assert paired.excluded[["cfg.disturbance.name", "replicate"]].values.tolist() == [["c1", 2]]
    assert paired.excluded["reason"].tolist() == ["B diverged: leg 2 left its stroke"]


def test_summary_has_one_row_per_condition_in_order():
    rng = np.random.default_rng(4)
    pairs = pd.DataFrame(
        {
            "cond": np.repeat(["nominal", "step", "single"], [20, 20, 1]),
            "err_b": rng.lognormal(0.0, 0.4, 41),
        }
    )
    pairs["err_a"] = pairs["err_b"] * np.where(pairs["cond"] == "step", 0.6, 1.0)
    pairs.loc[pairs["cond"] == "nominal", "err_a"] *= rng.lognormal(0.0, 0.2, 20)
    summary = ratio_summary(pairs, "err", ["cond"])
    assert list(summary.columns) == ["cond", *SUMMARY_COLUMNS]
    assert summary["cond"].tolist() == ["nominal", "step", "single"]
    assert summary["n"].tolist() == [20, 20, 1]
    step = summary.set_index("cond").loc["step"]
    assert step["median_ratio"] == pytest.approx(0.6)
    assert step["reason"].startswith("all 20 ratios equal 0.6")
    assert summary.set_index("cond").loc["single", "reason"] == "one pair: no interval"


def test_the_sweep_and_the_study_report_draw_the_same_interval_from_the_same_pairs():
    # One bootstrap for every report: the sweep report resamples its pairs' ratios, the study
    # report the pairs' two metrics, with the same resamples, so the intervals are identical.
    rng = np.random.default_rng(11)
    b = rng.lognormal(0.0, 0.5, 30)
    a = b * rng.lognormal(math.log(0.9), 0.2, 30)
    ratios = paired_ratio(a, b)
    pairs = pd.DataFrame(
        {f"{kind}ratio {axis} max": ratios for kind in ("", "matched ") for axis in ("x", "y")}
        | {f"{kind}ratio phi max": ratios for kind in ("", "matched ")}
    )
    sweep = matched_summary(pairs).iloc[0]
    study = ratio_statistics(a, b)
    assert (sweep["vs adaptive low"], sweep["vs adaptive high"]) == (study.ci_low, study.ci_high)
    assert sweep["vs adaptive"] == study.median_ratio
    assert study.ci_low < study.median_ratio < study.ci_high


def test_bootstrap_interval_of_too_few_or_identical_pairs():
    assert all(math.isnan(end) for end in bootstrap_interval(np.median, (np.array([1.0]),)))
    assert bootstrap_interval(np.median, (np.full(5, 0.7),)) == (0.7, 0.7)
    # No benefit at all in a resample: the surviving share is undefined there, not an error.
    assert math.isnan(surviving_fraction(np.ones(3), np.full(3, 0.9)))
