"""The printed A-S feedback split into what plain adaptive control could match and what it
could not (issue 16), recomputed after a run from its logged signals.

Expanded, the printed law's feedback ``-K_r r - K_e e*`` is the sum of

- velocity: ``-[K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C] e_dot``,
- position: ``-(K_r Lambda + K_e) e``,
- coupling: ``-(K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot``,

because ``eps = K_C (q_dot - J_P(X_hat) X_d_dot) = K_C (e_dot + (J_P(X_d) - J_P(X_hat)) X_d_dot)``.
Plain adaptive control with the matched gains
(:func:`~prr_experiments.control.gains.matched_adaptive_gains`) has the first two and not
the third; its model term ``Y(q, q_dot, u', u_dot') theta_hat`` also differs from A-S's
``Y(q, q_dot, u, u_dot) theta_hat``, at the same ``theta_hat``. Both differences are computed
here, sample by sample, with the controller's own model (geometry, gains) from what the run
logged: the measured ``q``, ``q_dot``, the controller's pose estimate ``X_hat``, the
``theta_hat`` it used (logged after the previous sample) and the reference. Nothing in the
compiled closed loop is involved. Slider forces in N, shape (n, 3).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.controller import Controller
from prr_experiments.control.filters import backward_difference, low_pass
from prr_experiments.control.gains import matched_adaptive_gains, printed_feedback_gains
from prr_experiments.control.laws.adaptive import SyncGains
from prr_experiments.control.laws.as_printed import (
    AccelerationEstimate,
    PrintedASLaw,
    printed_reference,
)
from prr_experiments.control.motion import desired_joint_motion
from prr_experiments.control.records import ReferenceSample
from prr_experiments.robot.dynamics import (
    friction_regressor_into,
    new_state_terms,
    regressor_into,
    state_terms_into,
)
from prr_experiments.robot.geometry import N_PARAMETERS
from prr_experiments.robot.kinematics import inverse3_into, jacobian_into


class FeedbackParts(NamedTuple):
    """A run's A-S feedback and model terms, per sample and leg (N), each (n, 3).

    ``velocity + position + coupling`` is the feedback ``-K_r r - K_e e*``; ``model`` is
    ``Y(q, q_dot, u, u_dot) theta_hat`` with the run's ``u``; ``matched_model`` the same with
    the matched plain adaptive ``u' = q_d_dot - Lambda' e``, ``u_dot' = q_d_ddot - Lambda' e_dot``.
    Rows where the controller's model could not be evaluated are NaN.
    """

    velocity: np.ndarray
    position: np.ndarray
    coupling: np.ndarray
    model: np.ndarray
    matched_model: np.ndarray

    @property
    def feedback(self) -> np.ndarray:
        """``-K_r r - K_e e*`` (N), (n, 3)."""
        return self.velocity + self.position + self.coupling

    @property
    def model_difference(self) -> np.ndarray:
        """``Y theta_hat`` with A-S's ``u`` minus with the matched adaptive ``u'`` (N), (n, 3)."""
        return self.model - self.matched_model


@jit(inline=True)
def _model_terms_into(measured, references_per_law, coulomb_velocity, theta, regressor, out):
    """``Y(q, q_dot, u, u_dot) theta`` with A-S's ``(u, u_dot)`` (rows 0-1 of
    ``references_per_law``) into ``out[0]`` and with the matched adaptive ``(u', u_dot')``
    (rows 2-3) into ``out[1]`` (N, (3,) each)."""
    count = theta.shape[0]
    for which in range(2):
        rate = references_per_law[2 * which]
        accel_ref = references_per_law[2 * which + 1]
        regressor_into(measured, rate, accel_ref, regressor)
        if count > N_PARAMETERS:
            friction_regressor_into(rate, coulomb_velocity, regressor)
        for leg in range(3):
            model = 0.0
            for c in range(count):
                model += regressor[leg, c] * theta[c]
            out[which, leg] = model


@jit
def _parts_into(
    geometry, law, feedback_gains, matched_lambda, period, coulomb_velocity, logged, out
):  # fmt: skip
    """Fill ``out`` (5, n, 3): velocity, position, coupling, model, matched model, per sample.

    Mirrors :func:`~prr_experiments.control.step.controller_step` with the printed law
    (:func:`~prr_experiments.control.laws.as_printed.printed_reference`), from the logged
    measurements (``logged``: references, q, q_dot, pose estimate, theta used) instead of a
    live loop; the filtered-difference acceleration is replayed from ``q_dot``.
    """
    references, q, q_dot, pose_estimate, theta_used = logged
    # Per-leg loops and work arrays made once: numba compiles ``a @ x`` into a BLAS call and
    # every array expression into an allocation, which made this 30 ms a run (40 % of the
    # simulation it decomposes) before.
    desired = new_state_terms()
    measured = new_state_terms()
    jac = np.empty((3, 3))
    jac_inv = np.empty((3, 3))
    pose_rate = np.empty(3)
    count = theta_used.shape[1]
    regressor = np.zeros((3, count))
    references_per_law = np.empty((4, 3))  # u, u_dot of A-S; u', u_dot' of matched adaptive
    gains = law.gains
    gamma, lam, sync_gain = gains.Gamma, gains.Lambda, gains.K_C
    filter_acceleration = law.acceleration_estimate == AccelerationEstimate.FILTERED_DIFFERENCE
    alpha = math.exp(-law.acceleration_filter_rate * period)
    filtered = np.zeros(3)
    for k in range(q.shape[0]):
        rate_d = references[k, 3:6]
        accel_d = references[k, 6:9]
        pose = pose_estimate[k]
        # The controller's own desired joint motion (its inertia basis is not needed here).
        reference = ReferenceSample(references[k, 0:3], rate_d, accel_d)
        ok, q_d_dot, q_d_ddot = desired_joint_motion(geometry, reference, desired, False)
        ok = ok and jacobian_into(geometry, pose, q[k], jac) != 0.0
        ok = ok and inverse3_into(jac, jac_inv) != 0.0
        if not ok:
            out[:, k, :] = np.nan
            continue
        if filter_acceleration:
            for leg in range(3):
                raw = backward_difference(q_dot[k, leg], q_dot[k - 1, leg], period, k == 0)
                filtered[leg] = low_pass(filtered[leg], raw, alpha)
        for r in range(3):
            pose_rate[r] = jac_inv[r, 0] * q_dot[k, 0] + jac_inv[r, 1] * q_dot[k, 1]
            pose_rate[r] += jac_inv[r, 2] * q_dot[k, 2]
        state_terms_into(geometry, pose, pose_rate, measured, True)
        jac_rate = measured.jacobian_rate
        for leg in range(3):
            along = 0.0  # J_P(X_hat) X_d_dot
            along_rate = 0.0  # J_P_dot(X_hat) X_d_dot
            along_accel = 0.0  # J_P(X_hat) X_d_ddot
            for c in range(3):
                along += jac[leg, c] * rate_d[c]
                along_rate += jac_rate[leg, c] * rate_d[c]
                along_accel += jac[leg, c] * accel_d[c]
            tracking = q[k, leg] - desired.q[leg]
            tracking_rate = q_dot[k, leg] - q_d_dot[leg]
            out[0, k, leg] = -feedback_gains.velocity[leg] * tracking_rate
            out[1, k, leg] = -feedback_gains.position[leg] * tracking
            out[2, k, leg] = -feedback_gains.coupling[leg] * (q_d_dot[leg] - along)
            # A-S's u and u_dot (printed law), with its acceleration estimate.
            eps = sync_gain[leg] * (q_dot[k, leg] - along)
            accel = filtered[leg] if filter_acceleration else q_d_ddot[leg]
            _, ref_rate, ref_accel = printed_reference(
                gamma[leg], lam[leg], sync_gain[leg], tracking, tracking_rate, eps,
                q_d_dot[leg], q_d_ddot[leg], accel, accel - along_rate - along_accel,
            )  # fmt: skip
            references_per_law[0, leg] = ref_rate
            references_per_law[1, leg] = ref_accel
            # The matched plain adaptive controller: Gamma = 0, Lambda'.
            references_per_law[2, leg] = q_d_dot[leg] - matched_lambda[leg] * tracking
            references_per_law[3, leg] = q_d_ddot[leg] - matched_lambda[leg] * tracking_rate
        _model_terms_into(measured, references_per_law, coulomb_velocity, theta_used[k],
                          regressor, out[3:, k])  # fmt: skip


def feedback_parts(controller: Controller, result, references: np.ndarray) -> FeedbackParts | None:
    """The decomposition of a run of ``controller`` (None unless it runs the printed A-S law,
    plain adaptive included; the Lyapunov variant's feedback has another form).

    Parameters
    ----------
    controller : Controller
        The controller of the run (its own model: geometry and gains).
    result : SimulationResult
        The run: ``q_measured``, ``q_dot_measured``, ``pose_estimate``, ``theta_hat`` and
        ``theta_nominal`` are read.
    references : ndarray, shape (n_samples, 9)
        ``X_d, X_d_dot, X_d_ddot`` at the run's samples (at least as many as it logged).
    """
    params = controller.params
    if not isinstance(params.law, PrintedASLaw):
        return None
    count = result.time.size
    sync = params.law.gains
    matched = matched_adaptive_gains(sync.K_r, sync.K_e, sync.Gamma, sync.Lambda, sync.K_C)
    # The theta_hat a sample used is the one logged after the sample before (nominal first).
    theta_used = np.vstack([result.theta_nominal[None, :], result.theta_hat[:-1]])
    logged = tuple(
        np.ascontiguousarray(values, dtype=float)
        for values in (
            references[:count],
            result.q_measured,
            result.q_dot_measured,
            result.pose_estimate,
            theta_used,
        )
    )
    out = np.empty((5, count, 3))
    _parts_into(
        params.geometry,
        params.law,
        printed_feedback_gains(sync.K_r, sync.K_e, sync.Gamma, sync.Lambda, sync.K_C),
        np.broadcast_to(np.asarray(matched["Lambda"], dtype=float), (3,)).copy(),
        float(params.period),
        float(params.estimator.coulomb_velocity),
        logged,
        out,
    )
    return FeedbackParts(*out)


def _norm_rms(values: np.ndarray) -> float:
    """RMS over the samples of the per-sample norm over the legs (N)."""
    norms = np.linalg.norm(values, axis=1)
    norms = norms[np.isfinite(norms)]
    return float(np.sqrt(np.mean(norms**2))) if norms.size else math.nan


def decomposition_metrics(parts: FeedbackParts) -> dict[str, float]:
    """RMS (over samples, of the norm over the legs; N) of each part of the decomposition.

    Keys: ``feedback_velocity_rms_N``, ``feedback_position_rms_N``, ``feedback_coupling_rms_N``
    and ``model_term_difference_rms_N`` (A-S's ``Y theta_hat`` minus the matched adaptive
    one's, at the same ``theta_hat``).
    """
    return {
        "feedback_velocity_rms_N": _norm_rms(parts.velocity),
        "feedback_position_rms_N": _norm_rms(parts.position),
        "feedback_coupling_rms_N": _norm_rms(parts.coupling),
        "model_term_difference_rms_N": _norm_rms(parts.model_difference),
    }


def applied_gain_metrics(controller: Controller) -> dict[str, float]:
    """The gains an A-S-family controller runs with, for ``metrics.json`` (empty for others).

    ``applied_<gain>`` (``K_r``, ``K_e``, ``Gamma``, ``Lambda``, ``K_C``: what the compiled law
    reads, so for ``adaptive_matched`` the derived ``K_r'`` and ``Lambda'``),
    ``feedback_velocity_gain_Nspm`` and ``feedback_position_gain_Npm`` (the ``e_dot`` and ``e``
    gains of the printed law, :func:`~prr_experiments.control.gains.printed_feedback_gains`).
    Per leg (``applied_K_r_1`` ...) when the legs differ, else one value.
    """
    sync = getattr(controller.params.law, "gains", None)
    if not isinstance(sync, SyncGains):
        return {}
    values = {f"applied_{name}": getattr(sync, name) for name in SyncGains._fields}
    gains = printed_feedback_gains(sync.K_r, sync.K_e, sync.Gamma, sync.Lambda, sync.K_C)
    values["feedback_velocity_gain_Nspm"] = gains.velocity
    values["feedback_position_gain_Npm"] = gains.position
    metrics = {}
    for key, value in values.items():
        value = np.asarray(value, dtype=float)
        if np.all(value == value[0]):
            metrics[key] = float(value[0])
        else:
            metrics.update({f"{key}_{leg + 1}": float(v) for leg, v in enumerate(value)})
    return metrics
