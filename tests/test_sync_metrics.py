"""The synchronization family's metrics as pure functions (SPEC 15): the contour error, the
legs' synchronization error ``L e`` and the coupling's share of the feedback force."""

import inspect

import numpy as np
import pytest

from prr_experiments.control.laws.contouring import contouring_controller
from prr_experiments.metrics import (
    CONTOUR_SPEED_THRESHOLD,
    contour_error,
    coupling_metrics,
    coupling_share,
    leg_synchronization_error,
    objective_names,
    run_metrics,
)

RNG = np.random.default_rng(7)


def _path(count=40):
    """Random path velocities well above the threshold (m/s), (count, 3), and their unit
    tangents and normals (the tangent turned by +90 deg), (count, 2) each."""
    rate = np.column_stack([RNG.normal(size=(count, 2)) * 0.3, RNG.normal(size=count)])
    rate[:, :2] += np.sign(rate[:, :2]) * 0.01  # every speed above 10 mm/s
    tangent = rate[:, :2] / np.linalg.norm(rate[:, :2], axis=1, keepdims=True)
    return rate, tangent, np.column_stack([-tangent[:, 1], tangent[:, 0]])


def test_an_offset_along_the_path_is_no_contour_error():
    rate, tangent, _ = _path()
    sizes = RNG.uniform(1e-6, 1e-3, size=(len(rate), 1))
    np.testing.assert_allclose(contour_error(sizes * tangent, rate), 0.0, atol=1e-18)


def test_an_offset_across_the_path_is_its_size_signed_to_the_left():
    rate, tangent, normal = _path()
    sizes = RNG.uniform(1e-6, 1e-3, size=len(rate))
    offsets = sizes[:, None] * normal + RNG.uniform(-1e-3, 1e-3, (len(rate), 1)) * tangent
    np.testing.assert_allclose(contour_error(offsets, rate), sizes, rtol=1e-12)
    np.testing.assert_allclose(contour_error(-offsets, rate), -sizes, rtol=1e-12)


def test_below_the_threshold_the_whole_position_error_counts():
    offsets = np.array([[3e-4, -4e-4], [1e-5, 0.0]])
    slow = np.array([[0.0, 0.0, 5.0], [6e-4, 8e-4, 0.0]])  # 0 and exactly 1 mm/s
    np.testing.assert_allclose(contour_error(offsets, slow), [5e-4, 1e-5], rtol=1e-15)


def test_the_threshold_is_the_contouring_laws_default():
    default = inspect.signature(contouring_controller).parameters["v_min"].default
    assert CONTOUR_SPEED_THRESHOLD == default


def test_equal_leg_errors_are_no_leg_synchronization_error():
    sizes = RNG.normal(size=(20, 1)) * 1e-3
    np.testing.assert_array_equal(leg_synchronization_error(sizes * np.ones(3)), 0.0)
    e = RNG.normal(size=(20, 3))
    expected = 2 * e - np.roll(e, -1, axis=1) - np.roll(e, 1, axis=1)  # (L e)_i, Sun 2003
    # Summed in another order than the metric's: equal to rounding of the terms' size (an
    # entry that cancels to near 0 can differ by an ulp of its terms, not of itself).
    rounding = 1e-14 * np.abs(e).max()
    np.testing.assert_allclose(leg_synchronization_error(e), expected, rtol=1e-14, atol=rounding)
    # One leg off by d: |L e| = d |(2, -1, -1)| = sqrt(6) d.
    one = np.array([[0.0, 2e-4, 0.0]])
    assert np.linalg.norm(leg_synchronization_error(one)) == pytest.approx(np.sqrt(6) * 2e-4)


def test_coupling_share_is_the_ratio_of_the_rms_norms():
    feedback = RNG.normal(size=(50, 3))
    assert coupling_share(np.zeros((50, 3)), feedback) == 0.0
    assert coupling_share(0.25 * feedback, feedback) == pytest.approx(0.25, rel=1e-14)
    # NaN rows (the model could not be evaluated) count in neither.
    feedback[3] = np.nan
    coupling = 0.5 * np.nan_to_num(feedback)
    assert coupling_share(coupling, feedback) == pytest.approx(0.5, rel=1e-14)
    assert np.isnan(coupling_share(np.ones((4, 3)), np.zeros((4, 3))))
    metrics = coupling_metrics(feedback, coupling)
    assert metrics["coupling_share"] == pytest.approx(
        metrics["coupling_force_rms_N"] / metrics["feedback_force_rms_N"], rel=1e-14
    )


def test_every_run_has_the_family_metrics_on_the_truth():
    """``run_metrics`` of a run: the contour error on the true pose, ``|L e|`` on the true
    slider positions, in mm; sweepers may optimise them."""
    from prr_experiments.experiment import load_config, run_experiment

    outcome = run_experiment(load_config(["sim.duration=0.01"]))
    result, metrics = outcome.result, outcome.metrics
    contour = np.abs(contour_error(result.pose_error, result.pose_rate_desired)) * 1e3
    assert metrics["contour_err_max_mm"] == pytest.approx(np.max(contour))
    assert metrics["contour_err_rms_mm"] == pytest.approx(np.sqrt(np.mean(contour**2)))
    legs = leg_synchronization_error(result.q - result.q_desired)
    expected = np.sqrt(np.mean(np.sum(legs**2, axis=1))) * 1e3
    assert metrics["leg_sync_err_rms_mm"] == pytest.approx(expected)
    assert 0 < metrics["contour_err_rms_mm"] < metrics["position_err_rms_mm"]
    assert {"contour_err_rms_mm", "contour_err_max_mm", "leg_sync_err_rms_mm"} <= set(
        objective_names()
    )
    assert set(run_metrics(result)) <= set(metrics)
