"""The numbers of a sweep report on synthetic frames: pairing and the gain-matched summary."""

import math

import numpy as np
import pandas as pd
import pytest

from prr_experiments.control.decomposition import FeedbackParts, decomposition_metrics
from prr_experiments.reports.analysis import matched_summary, quartiles
from prr_experiments.reports.columns import swept_variables
from prr_experiments.reports.pairing import pair_controllers
from prr_experiments.reports.statistics import surviving_fraction
from prr_experiments.reports.sweep import DECOMPOSITION_METRICS


def _run(controller, payload, x_error, gamma=1.03, k_e=50.4, variant=None):
    row = {
        "cfg.controller.name": controller,
        "cfg.payload.mass": payload,
        "cfg.controller.K_r": 18.0,
        "cfg.controller.K_e": k_e,
        "cfg.controller.Lambda": 0.04,
        "status": "completed",
        "run_dir": f"{controller}-{payload}-{gamma}-{k_e}-{variant}",
    }
    if controller != "adaptive":
        row |= {"cfg.controller.Gamma": gamma, "cfg.controller.K_C": 1.0}
    if controller == "as":
        row["cfg.controller.variant"] = variant or "printed"
    for metric in ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg"):
        row[metric] = x_error
    for metric in ("x_err_rms_mm", "y_err_rms_mm", "phi_err_rms_deg"):
        row[metric] = x_error / 2
    return row


def test_pairing_finds_the_matched_partner_with_the_same_as_gains():
    frame = pd.DataFrame(
        [
            _run("as", 0.0, -0.9),
            _run("adaptive", 0.0, -1.0),
            _run("adaptive_matched", 0.0, -0.95),
            # A matched run of other A-S gains (Gamma 2) is not this A-S run's partner.
            _run("adaptive_matched", 0.0, -0.5, gamma=2.0),
            _run("as", 0.0, -0.4, gamma=2.0),
            _run("as", 1.0, -1.8),
            _run("adaptive", 1.0, -2.0),
        ]
    )
    pairs = pair_controllers(frame, swept_variables(frame)).set_index("as run")
    first = pairs.loc["as-0.0-1.03-50.4-None"]
    assert first["matched run"] == "adaptive_matched-0.0-1.03-50.4-None"
    assert first["ratio x max"] == pytest.approx(0.9)
    assert first["matched ratio x max"] == pytest.approx(0.9 / 0.95)
    assert pairs.loc["as-0.0-2.0-50.4-None", "matched run"] == "adaptive_matched-0.0-2.0-50.4-None"
    assert pairs.loc["as-0.0-2.0-50.4-None", "matched ratio x max"] == pytest.approx(0.8)
    # No matched run at payload 1: the pair keeps its plain-adaptive ratio and has none.
    assert pairs.loc["as-1.0-1.03-50.4-None", "matched run"] is None
    assert math.isnan(pairs.loc["as-1.0-1.03-50.4-None", "matched ratio x max"])


def test_the_lyapunov_variant_has_no_matched_partner():
    frame = pd.DataFrame(
        [
            _run("as", 0.0, -0.9, variant="lyapunov"),
            _run("adaptive", 0.0, -1.0),
            _run("adaptive_matched", 0.0, -0.95),
        ]
    )
    pairs = pair_controllers(frame, swept_variables(frame))
    assert pairs["matched run"].tolist() == [None]


def test_surviving_fraction_known_answers():
    # A-S 10 % better than plain adaptive, 2 % better than matched: a fifth survives.
    assert surviving_fraction(np.array([0.9]), np.array([0.98])) == pytest.approx(0.2)
    assert surviving_fraction(np.array([0.9, 0.8, 0.95]), np.array([0.9, 0.8, 0.95])) == 1.0
    assert surviving_fraction(np.array([0.9]), np.array([1.0])) == 0.0
    assert math.isnan(surviving_fraction(np.array([1.0]), np.array([0.9])))


def test_matched_summary_medians_and_intervals():
    rng = np.random.default_rng(4)
    rows = []
    for k in range(40):
        adaptive, matched = 0.9 + 0.02 * rng.normal(), 0.99 + 0.005 * rng.normal()
        rows.append(
            {"payload.mass": k % 2}
            | {f"ratio {axis} max": adaptive for axis in ("x", "y", "phi")}
            | {f"matched ratio {axis} max": matched for axis in ("x", "y", "phi")}
        )
    pairs = pd.DataFrame(rows)
    summary = matched_summary(pairs)
    assert summary["axis"].tolist() == ["x max", "y max", "phi max"]
    x = summary.iloc[0]
    assert x["pairs"] == 40
    assert x["vs adaptive"] == pytest.approx(np.median(pairs["ratio x max"]))
    assert x["vs matched"] == pytest.approx(np.median(pairs["matched ratio x max"]))
    assert x["surviving"] == pytest.approx((1 - x["vs matched"]) / (1 - x["vs adaptive"]))
    for name in ("vs adaptive", "vs matched", "surviving"):
        assert x[f"{name} low"] < x[name] < x[f"{name} high"], name
    by_payload = matched_summary(pairs, "payload.mass")
    assert sorted(by_payload["payload.mass"].unique()) == [0, 1]
    assert set(by_payload["pairs"]) == {20}
    assert matched_summary(pairs.drop(columns=[c for c in pairs if "matched" in c])).empty


def test_the_report_reads_the_decomposition_metrics_by_their_names():
    zeros = np.zeros((2, 3))
    assert tuple(decomposition_metrics(FeedbackParts(*[zeros] * 5))) == DECOMPOSITION_METRICS


def test_quartiles_per_group_are_the_25th_50th_and_75th_percentiles():
    values = pd.Series([1.0, 2.0, 3.0, 4.0, 5.0, 10.0, 10.0, 10.0])
    groups = pd.Series(["a"] * 5 + ["b"] * 3)
    spread = quartiles(values, groups)
    assert spread.index.tolist() == ["a", "b"]
    assert spread.loc["a"].tolist() == [2.0, 3.0, 4.0]  # linear interpolation, numpy's default
    assert spread.loc["b"].tolist() == [10.0, 10.0, 10.0]
