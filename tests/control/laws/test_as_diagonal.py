"""The diagonal partner of A-S (``controller=as_diagonal``): the general rule of SPEC 15
applied to the printed A-S law gives the gain-matched plain adaptive controller."""

import numpy as np

from prr_experiments.control import (
    EstimatorSettings,
    adaptive_matched_controller,
    as_controller,
    matched_adaptive_gains,
    printed_feedback_gains,
)
from prr_experiments.control.gains import diagonal_part
from prr_experiments.experiment import build_experiment, load_config
from tests.control.laws.conftest import assert_relatively_close, random_sample

OFF = EstimatorSettings(mode="none")
GAINS = dict(K_r=[18.0, 30.0, 5.0], K_e=[50.4, 2e3, 7.0], Gamma=[1.03, 0.2, 3.0])
GAINS.update(Lambda=[0.04, 5.0, 120.0], K_C=[1.0, 0.5, 2.0])


def _feedback(controller, signals):
    """The feedback part of a sample's force, ``-K_r r - K_e e*`` (N)."""
    sync = controller.params.law.gains
    return -sync.K_r * signals.sliding_variable - sync.K_e * signals.coupled_error


def _steps(robot, controllers, seed, moving):
    """50 random states: ``(reference, signals of each controller, e, e_dot)`` each."""
    rng = np.random.default_rng(seed)
    rows = []
    for _ in range(50):
        reference, pose, q, q_dot = random_sample(robot, rng, moving)
        steps = [c.step(c.initial_state(pose), reference, q, q_dot) for c in controllers]
        rows.append((reference, steps, steps[0].tracking_error, q_dot - steps[0].q_dot_desired))
    return rows


def test_as_gains_are_diagonal_and_the_partner_has_them(robot):
    """At a resting reference A-S's feedback is ``-G_v e_dot - G_p e`` (the Jacobian-difference
    term vanishes): the gains identified from 50 random states are diagonal, equal to
    ``printed_feedback_gains``, and the partner's (``as_diagonal``) are the same."""
    synchronized = as_controller(robot, estimator=OFF, **GAINS)
    partner = adaptive_matched_controller(robot, estimator=OFF, **GAINS)
    rows = _steps(robot, (synchronized, partner), 41, moving=False)
    states = np.array([np.concatenate([e, rate]) for _, _, e, rate in rows])
    derived = printed_feedback_gains(*(np.asarray(GAINS[k]) for k in GAINS))
    expected = np.hstack([np.diag(derived.position), np.diag(derived.velocity)])
    for index, controller in enumerate((synchronized, partner)):
        forces = np.array([_feedback(controller, steps[index]) for _, steps, _, _ in rows])
        identified = -np.linalg.lstsq(states, forces, rcond=None)[0].T
        np.testing.assert_allclose(identified, expected, rtol=1e-9, atol=1e-9 * expected.max())
    for block in (identified[:, :3], identified[:, 3:]):
        np.testing.assert_allclose(block - diagonal_part(block), 0.0, atol=1e-9 * expected.max())


def test_as_is_its_partner_plus_the_inter_leg_part(robot):
    """At 50 random moving states A-S's feedback force is the partner's plus the inter-leg
    part of SPEC 15, ``-(K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot``
    (to 1e-12)."""
    synchronized = as_controller(robot, estimator=OFF, **GAINS)
    partner = adaptive_matched_controller(robot, estimator=OFF, **GAINS)
    K_r, K_e, Gamma, Lambda, K_C = (np.asarray(GAINS[k]) for k in GAINS)
    parts, feedbacks = [], []
    for reference, (signals, partner_signals), _, _ in _steps(
        robot, (synchronized, partner), 42, moving=True
    ):
        pose_d, rate_d = reference[:3], reference[3:6]
        jacobian_difference = robot.jacobian(pose_d) - robot.jacobian(signals.pose_estimate)
        inter_leg = -(K_r * Lambda + K_e) * Gamma * K_C * (jacobian_difference @ rate_d)
        difference = _feedback(synchronized, signals) - _feedback(partner, partner_signals)
        assert_relatively_close(difference, inter_leg)
        parts.append(inter_leg)
        feedbacks.append(_feedback(partner, partner_signals))
    # ... and the inter-leg part is not negligible at these states (3 % of the feedback force).
    assert np.sqrt(np.mean(np.square(parts))) > 0.01 * np.sqrt(np.mean(np.square(feedbacks)))


def test_as_diagonal_option_is_the_matched_controller_under_its_name():
    cfg = load_config(["controller=as_diagonal", "controller.K_e=200"])
    controller = build_experiment(cfg).controller
    assert controller.kind == "as_diagonal"
    matched = matched_adaptive_gains(K_r=18.0, K_e=200.0, Gamma=1.03, Lambda=0.04, K_C=1.0)
    gains = controller.params.law.gains
    np.testing.assert_array_equal(gains.K_r, matched["K_r"])
    np.testing.assert_array_equal(gains.Lambda, matched["Lambda"])
    np.testing.assert_array_equal(gains.K_e, np.full(3, 200.0))
    np.testing.assert_array_equal(gains.Gamma, np.zeros(3))
