"""Per-leg friction in the adaptive controllers' regressor (SPEC 13)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, as_controller, regressor_column_rms
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.robot.dynamics import friction_regressor_into
from prr_experiments.sim import reference_samples, sample_times

FRICTION = [
    "platform_mass",
    "platform_inertia",
    "slider_effective_mass",
    "coulomb_1",
    "coulomb_2",
    "coulomb_3",
]


def test_friction_columns_times_theta_are_the_coulomb_and_viscous_force():
    velocity = np.array([0.002, -0.0005, 0.03])
    regressor = np.full((3, 12), 7.0)
    friction_regressor_into(velocity, 1e-3, regressor)
    coulomb, viscous = np.array([8.0, 10.0, 12.0]), np.array([2.0, 0.5, 1.0])
    force = regressor[:, 6:] @ np.concatenate([coulomb, viscous])
    np.testing.assert_allclose(force, coulomb * np.tanh(velocity / 1e-3) + viscous * velocity)
    assert np.all(regressor[:, :6] == 7.0)  # the rigid-body columns are left alone


def test_initial_gain_is_scaled_for_the_friction_columns_too(robot):
    references = reference_samples(tr.MultiSine(duration_s=0.5), sample_times(0.5, 500.0))
    rms = regressor_column_rms(robot, references, 12, 1e-3)
    np.testing.assert_array_equal(rms[:6], regressor_column_rms(robot, references))
    q_dot = np.array([robot.jacobian(row[:3]) @ row[3:6] for row in references])
    expected = np.sqrt(np.sum(np.tanh(q_dot / 1e-3) ** 2, axis=0) / (3 * len(references)))
    np.testing.assert_allclose(rms[6:9], expected, rtol=1e-12)
    estimator = EstimatorSettings(estimated=FRICTION)
    controller = as_controller(robot, estimator=estimator, references=references)
    initial = controller.params.estimator.initial_gain
    np.testing.assert_allclose(initial[6:9], 20.0 / expected**2, rtol=1e-12)
    assert np.all(initial[9:] == 0) and controller.params.theta_nominal.size == 12
    assert np.all(controller.params.theta_nominal[6:] == 0)  # friction unknown at the start


@pytest.mark.slow
def test_the_controller_learns_each_legs_coulomb_friction_and_tracks_better():
    """Coulomb friction of 8, 10 and 12 N on the sliders: with the friction columns the
    estimates approach each leg's value at every checkpoint (0.5, 1, 2, 3 s) and end within 1 %,
    and the position error RMS falls to less than half of the controller's without them."""
    base = ["trajectory=multisine", "sim.duration=3.0", "friction=coulomb"]
    learning = run_experiment(load_config([*base, f"estimator.estimated=[{','.join(FRICTION)}]"]))
    blind = run_experiment(load_config(base))
    result = learning.result
    truth = result.theta_true[6:9]
    np.testing.assert_array_equal(truth, [8.0, 10.0, 12.0])
    errors = [
        np.max(np.abs(result.theta_hat[int(t * 1e4), 6:9] / truth - 1)) for t in (0.5, 1, 2, 3)
    ]
    assert all(b < a for a, b in zip(errors, errors[1:], strict=False)) and errors[-1] < 0.01
    assert learning.metrics["theta_coulomb_2_final_rel_err"] == pytest.approx(
        result.theta_hat[-1, 7] / 10.0 - 1
    )
    ratio = learning.metrics["position_err_rms_mm"] / blind.metrics["position_err_rms_mm"]
    assert ratio < 0.5 and math.isfinite(ratio)
