"""The coupling part of every law's feedback force, recomputed after a run from its logs
(SPEC 15): the law's feedback minus its diagonal partner's at the same controller state."""

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import EstimatorSettings, adaptive_controller, pd_controller
from prr_experiments.control.coupling import coupling_parts, error_integral
from prr_experiments.control.decomposition import feedback_parts
from prr_experiments.control.laws.contouring import contouring_controller
from prr_experiments.control.laws.cross_coupled import cross_coupled_controller
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.metrics import norm_rms
from prr_experiments.sim import PayloadSettings, SensorSettings, SimSettings, simulate
from tests.control.laws.conftest import PAPER_REFERENCES

OFF = EstimatorSettings(mode="none")
#: Measurement noise, so that the legs' errors differ from sample to sample.
NOISY = SimSettings(sensor=SensorSettings(position_noise=1e-6, velocity_noise=1e-4, seed=5))
#: Gains large enough that the coupling is a visible part of the force.
CROSS = dict(K_r=[18.0, 30.0, 5.0], K_e=[50.4, 2e3, 7.0], Lambda=[0.04, 5.0, 120.0], beta=3.0)
CONTOUR = dict(K_c=3e4, K_cd=4e2)
#: Samples at which the law and its partner are stepped again from the logged state.
SAMPLES = range(5, 300, 37)


def _run(robot, controller):
    result = simulate(robot, controller, tr.paper(), NOISY, PayloadSettings(mass=0.5))
    assert result.ok, result.reason
    return result, coupling_parts(controller, result, PAPER_REFERENCES)


def _close(actual, expected):
    scale = max(np.max(np.abs(expected)), 1e-300)
    np.testing.assert_allclose(actual, expected, rtol=0, atol=1e-9 * scale)


def _step(controller, result, k, integral=None):
    """``controller`` stepped at sample ``k`` of ``result`` (its logged reference and
    measurements), with the law's integral memory set to ``integral``."""
    state = controller.initial_state(result.pose_estimate[k])
    if integral is not None:
        state.law.integral[:] = integral
    return controller.step(
        state, PAPER_REFERENCES[k], result.q_measured[k], result.q_dot_measured[k]
    )


def _adaptive_feedback(gains, signals):
    return -gains.K_r * signals.sliding_variable - gains.K_e * signals.coupled_error


def test_cross_coupled_coupling_is_the_law_minus_its_partner(robot):
    """The integral rebuilt from the logged ``e`` is the law's (``e*_L = e + beta L sigma``);
    at logged samples the law's feedback minus the partner's (its memory ``2 sigma``) is the
    recomputed coupling, and the feedback is the logged ``-K_r r - K_e e*_L``."""
    law = cross_coupled_controller(robot, estimator=OFF, references=PAPER_REFERENCES, **CROSS)
    partner = cross_coupled_controller(robot, estimator=OFF, diagonal=True, **CROSS)
    result, parts = _run(robot, law)
    sigma = error_integral(result.tracking_error, float(law.params.period))
    _close(
        result.coupled_error - result.tracking_error,
        CROSS["beta"] * sigma @ law.params.law.coupling.T,
    )
    _close(parts.feedback, _adaptive_feedback(law.params.law, result))
    for k in SAMPLES:
        own = _step(law, result, k, law.params.law.coupling @ sigma[k])
        other = _step(partner, result, k, 2.0 * sigma[k])
        difference = _adaptive_feedback(law.params.law, own) - _adaptive_feedback(
            law.params.law, other
        )
        _close(parts.coupling[k], difference)
    assert norm_rms(parts.coupling) > 0.01 * norm_rms(parts.feedback)


@pytest.mark.parametrize("base_name", ["adaptive", "pd"])
def test_contouring_coupling_is_the_law_minus_its_partner(robot, base_name):
    """At logged samples the law's force minus the partner's is the recomputed coupling, and
    the feedback is the base's feedback plus the correction (the law's force minus the
    base's)."""

    def base():
        if base_name == "pd":
            return pd_controller(robot)
        return adaptive_controller(robot, estimator=OFF)

    law = contouring_controller(base(), **CONTOUR)
    partner = contouring_controller(base(), diagonal=True, **CONTOUR)
    result, parts = _run(robot, law)
    for k in SAMPLES:
        own, other, plain = (_step(c, result, k) for c in (law, partner, base()))
        _close(parts.coupling[k], own.force - other.force)
        if base_name == "pd":
            gains = law.params.law.base
            rate = result.q_dot_measured[k] - plain.q_dot_desired
            base_feedback = -gains.K_p * plain.tracking_error - gains.K_d * rate
        else:
            base_feedback = _adaptive_feedback(law.params.law.base.gains, plain)
        _close(parts.feedback[k], own.force - plain.force + base_feedback)
    assert norm_rms(parts.coupling) > 0.01 * norm_rms(parts.feedback)


def test_a_partners_coupling_is_zero(robot):
    for controller in (
        cross_coupled_controller(robot, diagonal=True, references=PAPER_REFERENCES),
        contouring_controller(
            adaptive_controller(robot, references=PAPER_REFERENCES), diagonal=True
        ),
        adaptive_controller(robot, references=PAPER_REFERENCES),
        pd_controller(robot),
    ):
        _, parts = _run(robot, controller)
        np.testing.assert_array_equal(parts.coupling, 0.0)
        assert norm_rms(parts.feedback) > 0


FAMILY = ("as", "as_diagonal", "cross_coupled", "cross_coupled_diagonal", "contouring")
FAMILY += ("contouring_diagonal", "adaptive", "pd")


@pytest.fixture(scope="module")
def family_metrics():
    """metrics.json of every family option on 10 ms of the paper move."""
    return {
        name: run_experiment(load_config([f"controller={name}", "sim.duration=0.01"])).metrics
        for name in FAMILY
    }


def test_every_law_writes_its_coupling_share(family_metrics):
    for name, metrics in family_metrics.items():
        assert metrics["feedback_force_rms_N"] > 0, name
        partner = name.endswith("_diagonal") or name in ("adaptive", "pd")
        assert (metrics["coupling_share"] == 0.0) == partner, (name, metrics["coupling_share"])


def test_as_share_is_the_decompositions_inter_leg_part(family_metrics, robot):
    """For A-S the coupling is the decomposition's coupling term: the same RMS, and its share
    is that RMS over the decomposition's feedback ``-K_r r - K_e e*``."""
    metrics = family_metrics["as"]
    assert metrics["coupling_force_rms_N"] == metrics["feedback_coupling_rms_N"] > 0
    outcome = run_experiment(load_config(["sim.duration=0.01"]))
    parts = feedback_parts(
        outcome.built.controller, outcome.result, outcome.built.setup.reference_array
    )
    assert metrics["coupling_share"] == pytest.approx(
        norm_rms(parts.coupling) / norm_rms(parts.feedback), rel=1e-14
    )
    assert metrics["feedback_force_rms_N"] == pytest.approx(norm_rms(parts.feedback), rel=1e-14)


def test_the_lyapunov_variant_has_no_split(robot):
    outcome = run_experiment(load_config(["controller.variant=lyapunov", "sim.duration=0.005"]))
    assert "coupling_share" not in outcome.metrics
    assert coupling_parts(outcome.built.controller, outcome.result, PAPER_REFERENCES) is None
