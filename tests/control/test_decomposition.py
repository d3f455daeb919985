"""The A-S feedback decomposition recomputed from a run's logged signals (issue 16)."""

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import (
    EstimatorSettings,
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.control.decomposition import (
    applied_gain_metrics,
    decomposition_metrics,
    feedback_parts,
)
from prr_experiments.sim import (
    PayloadSettings,
    SensorSettings,
    SimSettings,
    reference_samples,
    sample_times,
    simulate,
)

SETTINGS = SimSettings(
    sensor=SensorSettings(position_noise=1e-6, encoder_counts=4096, velocity="difference", seed=3)
)
FRICTION = ("platform_mass", "platform_inertia", "slider_effective_mass", "coulomb_1", "viscous_2")


def _run(robot, controller):
    result = simulate(robot, controller, tr.paper(), SETTINGS, PayloadSettings(mass=0.5))
    assert result.ok, result.reason
    references = reference_samples(tr.paper(), result.time)
    return result, feedback_parts(controller, result, references)


CASES = {
    "paper gains": {},
    "stiff, per leg": dict(K_r=[40.0, 60.0, 20.0], K_e=[2e4, 1e4, 3e4], Gamma=[0.5, 1.0, 2.0]),
    "friction columns": dict(estimator=EstimatorSettings(estimated=FRICTION)),
    "filtered difference": dict(accel_estimate="filtered_difference", Gamma=0.8),
}


@pytest.mark.parametrize("case", list(CASES))
def test_parts_sum_to_the_logged_feedback_and_force(robot, case):
    """velocity + position + coupling = -K_r r - K_e e* at every logged sample, and the model
    term recomputed from the logs plus that feedback is the force the controller commanded."""
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    controller = as_controller(robot, references=references, **CASES[case])
    result, parts = _run(robot, controller)
    sync = controller.params.law.gains
    logged = -sync.K_r * result.sliding_variable - sync.K_e * result.coupled_error
    scale = np.max(np.abs(logged))
    np.testing.assert_allclose(parts.feedback, logged, rtol=0, atol=1e-12 * scale)
    np.testing.assert_allclose(
        parts.model + parts.feedback,
        result.force,
        rtol=0,
        atol=1e-12 * np.max(np.abs(result.force)),
    )
    # Every part is there (the coupling term is not identically zero on a moving reference).
    metrics = decomposition_metrics(parts)
    assert all(value > 0 for value in metrics.values()), metrics


def test_plain_adaptive_has_no_coupling_and_no_model_difference(robot):
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    for make in (adaptive_controller, adaptive_matched_controller):
        controller = make(robot, references=references)
        result, parts = _run(robot, controller)
        assert np.all(parts.coupling == 0.0)
        # Its matched partner is itself: the same u, the same model term, bit for bit.
        np.testing.assert_array_equal(parts.model, parts.matched_model)
        rate_error = result.q_dot_measured - result.q_dot_desired
        np.testing.assert_allclose(parts.velocity, -controller.params.law.gains.K_r * rate_error)


def test_pd_and_the_lyapunov_variant_have_no_decomposition(robot):
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    for controller in (
        pd_controller(robot),
        as_controller(robot, references=references, variant="lyapunov"),
    ):
        result = simulate(robot, controller, tr.paper())
        assert feedback_parts(controller, result, references) is None
    assert applied_gain_metrics(pd_controller(robot)) == {}


def test_applied_gains_of_the_matched_controller(robot):
    references = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))
    metrics = applied_gain_metrics(adaptive_matched_controller(robot, references=references))
    assert metrics["applied_K_r"] == pytest.approx(89.1936, rel=1e-15)
    assert metrics["applied_Lambda"] == pytest.approx(0.72 / 89.1936, rel=1e-15)
    assert metrics["applied_Gamma"] == 0.0
    # Its e_dot and e gains are A-S's.
    reference = applied_gain_metrics(as_controller(robot, references=references))
    for key in ("feedback_velocity_gain_Nspm", "feedback_position_gain_Npm"):
        assert metrics[key] == pytest.approx(reference[key], rel=1e-14)
    per_leg = applied_gain_metrics(as_controller(robot, references=references, K_r=[1.0, 2.0, 3.0]))
    assert [per_leg[f"applied_K_r_{leg}"] for leg in (1, 2, 3)] == [1.0, 2.0, 3.0]
    assert "applied_K_r" not in per_leg and per_leg["applied_K_e"] == 50.4
