"""Model errors: the controller's model differs from the plant (SPEC 13)."""

from __future__ import annotations

import numpy as np
import pytest

from prr_experiments.control.model_error import ModelError, controller_model
from prr_experiments.experiment import load_config, run_experiment


def test_parameter_factors_scale_the_nominal_theta(robot):
    model, theta = controller_model(
        robot, ModelError(kind="parameters", factors=(0.6, 1, 1, 1, 1.2, 1))
    )
    assert model is robot
    np.testing.assert_allclose(theta / robot.theta, [0.6, 1, 1, 1, 1.2, 1])


def test_calibration_errors_move_the_controllers_geometry(robot):
    error = ModelError(
        kind="calibration", guide_angle_offsets=(0.01, 0.0, 0.0), link_length_error=1e-3
    )
    model, theta = controller_model(robot, error)
    np.testing.assert_allclose(model.link_length, robot.link_length + 1e-3)
    turned = np.arccos(model.geometry.guide_directions[0] @ robot.geometry.guide_directions[0])
    assert turned == pytest.approx(0.01, rel=1e-9)
    np.testing.assert_array_equal(
        model.geometry.guide_directions[1:], robot.geometry.guide_directions[1:]
    )
    np.testing.assert_array_equal(theta, robot.theta)


def test_random_errors_are_drawn_per_replicate_from_the_seed(robot):
    error = ModelError(kind="parameters", random=True, spread=0.2, seed=4)
    draws = [controller_model(robot, error, r)[1] / robot.theta for r in range(3)]
    assert not np.allclose(draws[0], draws[1])
    np.testing.assert_array_equal(draws[1], controller_model(robot, error, 1)[1] / robot.theta)
    assert all(np.all(np.abs(d - 1) <= 0.2) for d in draws)


@pytest.mark.slow
def test_the_estimator_learns_a_wrong_platform_mass_and_only_with_adaptation():
    """The controller believes the platform weighs 0.6 of the plant's 2.5 kg; on the multi-sine
    the composite estimator's error shrinks from 40 % at every checkpoint (0.5, 1, 2, 3 s) to
    under 3 % (2.6 % measured), and without adaptation it stays at 1.5 kg."""
    base = [
        "trajectory=multisine",
        "sim.duration=3.0",
        "mismatch=parameters",
        "mismatch.platform_mass=0.6",
    ]
    adapting = run_experiment(load_config(base)).result
    fixed = run_experiment(load_config([*base, "estimator=none"])).result
    truth = adapting.theta_true[0]
    assert adapting.theta_hat[0, 0] == pytest.approx(0.6 * truth, rel=1e-3)
    errors = [abs(adapting.theta_hat[int(t * 1e4), 0] / truth - 1) for t in (0.5, 1.0, 2.0, 3.0)]
    assert errors[0] < 0.1 and all(b < a for a, b in zip(errors, errors[1:], strict=False))
    assert errors[-1] < 0.03
    assert fixed.theta_hat[-1, 0] == pytest.approx(0.6 * truth)
