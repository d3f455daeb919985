"""The bounded-gain-forgetting composite estimator (SPEC 5.3, paper eqs. 16-18), compiled.

One call of :func:`update_estimate` per sample advances the filters, the gain matrix ``P`` and
``theta_hat`` of an :class:`~prr_experiments.control.records.EstimatorState` in place.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.records import EstimatorMode
from prr_experiments.robot.dynamics import friction_regressor_into, prediction_regressors_into
from prr_experiments.robot.geometry import N_PARAMETERS
from prr_experiments.robot.kinematics import inverse3_into
from prr_experiments.robot.linalg import mat_vec


@jit(inline=True)
def spectral_norm(gain, vector):
    """``||P||_2`` of the symmetric PSD ``P`` by power iteration warm-started from ``vector``.

    ``P`` changes little between samples, so two iterations from the last vector track the
    dominant eigenvalue; the Rayleigh quotient is returned and ``vector`` updated in place.
    """
    count = gain.shape[0]
    product = np.empty(count)
    for _ in range(2):
        size = 0.0
        for r in range(count):
            total = 0.0
            for c in range(count):
                total += gain[r, c] * vector[c]
            product[r] = total
            size += total * total
        size = math.sqrt(size)
        if size == 0.0:
            return 0.0
        for r in range(count):
            vector[r] = product[r] / size
    norm = 0.0
    for r in range(count):
        for c in range(count):
            norm += vector[r] * gain[r, c] * vector[c]
    return norm


@jit(inline=True)
def update_gain_matrix(gain, prediction_regressor, forgetting_rate, dt, gain_regressor, correction):
    """One exact step of ``d(P^-1)/dt = -lambda P^-1 + W^T W`` (Euler in ``P^-1``).

    ``P^-1 <- (1 - lambda dt) P^-1 + dt W^T W``, written with the matrix-inversion lemma so
    only a 3x3 system is solved:
    ``P <- [P - P W^T (((1 - lambda dt)/dt) I + W P W^T)^-1 W P] / (1 - lambda dt)``.
    ``P`` stays symmetric positive semi-definite for any ``dt`` (no step-size limit), and the
    directions with ``P = 0`` (parameters not estimated) stay zero. ``gain_regressor`` (n, 3)
    and ``correction`` (n, n) are work arrays.
    """
    keep = 1.0 - forgetting_rate * dt
    count = gain.shape[0]
    pw = gain_regressor
    for r in range(count):
        for j in range(3):
            total = 0.0
            for c in range(count):
                total += gain[r, c] * prediction_regressor[j, c]
            pw[r, j] = total
    inner = np.empty((3, 3))
    for i in range(3):
        for j in range(3):
            total = 0.0
            for c in range(count):
                total += prediction_regressor[i, c] * pw[c, j]
            inner[i, j] = total
        inner[i, i] += keep / dt
    inner_inv = np.empty((3, 3))
    if inverse3_into(inner, inner_inv) == 0.0:
        return
    for r in range(count):
        # (P W^T) (inner^-1) row r, then times (P W^T)^T.
        a0 = pw[r, 0] * inner_inv[0, 0] + pw[r, 1] * inner_inv[1, 0] + pw[r, 2] * inner_inv[2, 0]
        a1 = pw[r, 0] * inner_inv[0, 1] + pw[r, 1] * inner_inv[1, 1] + pw[r, 2] * inner_inv[2, 1]
        a2 = pw[r, 0] * inner_inv[0, 2] + pw[r, 1] * inner_inv[1, 2] + pw[r, 2] * inner_inv[2, 2]
        for c in range(count):
            correction[r, c] = a0 * pw[c, 0] + a1 * pw[c, 1] + a2 * pw[c, 2]
    for r in range(count):
        for c in range(count):
            gain[r, c] = (gain[r, c] - correction[r, c]) / keep
    # Symmetrize against rounding.
    for r in range(count):
        for c in range(r + 1, count):
            mean = 0.5 * (gain[r, c] + gain[c, r])
            gain[r, c] = mean
            gain[c, r] = mean


@jit(inline=True)
def filter_regressor(filtered, previous, current, alpha):
    """First-order filter ``lambda_f / (p + lambda_f)`` of a (3, n) signal sampled every period:
    ``F <- a F + (1 - a) (previous + current) / 2`` with ``a = exp(-lambda_f T)``, the
    trapezoidal average standing in for the input over the period (second-order accurate in
    ``lambda_f T``, not exact); ``previous`` becomes ``current``."""
    for r in range(3):
        for c in range(filtered.shape[1]):
            average = 0.5 * (previous[r, c] + current[r, c])
            filtered[r, c] = alpha * filtered[r, c] + (1.0 - alpha) * average
            previous[r, c] = current[r, c]


@jit(inline=True)
def prediction_regressor_into(params, period, first_sample, estimate, work, terms, pose_rate,
                              applied_force):  # fmt: skip
    """Advance the filters by one sample and write ``W`` into ``work.prediction`` (3, n), with
    ``W theta = F[F_a]`` for the true ``theta`` (SPEC 5.3: no acceleration needed)."""
    count = estimate.theta_hat.shape[0]
    alpha = math.exp(-params.filter_rate * period)
    momentum = work.momentum
    coriolis = work.coriolis
    friction = work.friction
    prediction_regressors_into(terms, pose_rate, momentum, coriolis, friction)
    if count > N_PARAMETERS:
        # The friction force is F_v(q_dot) = Y_v theta, with the per-leg columns at q_dot.
        friction_regressor_into(
            mat_vec(terms.jacobian, pose_rate), params.coulomb_velocity, friction
        )
    if first_sample:
        for r in range(3):
            for c in range(momentum.shape[1]):
                estimate.previous_momentum[r, c] = momentum[r, c]
                estimate.previous_coriolis[r, c] = coriolis[r, c]
                estimate.previous_friction[r, c] = friction[r, c]
    filter_regressor(estimate.filtered_momentum, estimate.previous_momentum, momentum, alpha)
    filter_regressor(estimate.filtered_coriolis, estimate.previous_coriolis, coriolis, alpha)
    filter_regressor(estimate.filtered_friction, estimate.previous_friction, friction, alpha)
    # The force was held over the last period, so its filter update is exact.
    filtered_force = estimate.filtered_force
    for r in range(3):
        filtered_force[r] = alpha * filtered_force[r] + (1.0 - alpha) * applied_force[r]
    prediction = work.prediction
    for r in range(3):
        for c in range(count):
            prediction[r, c] = (
                params.filter_rate * (momentum[r, c] - estimate.filtered_momentum[r, c])
                - estimate.filtered_coriolis[r, c]
                + estimate.filtered_friction[r, c]
            )


@jit(inline=True)
def prediction_error_of(params, estimate, prediction):
    """The prediction error ``e_1`` (3,) (N): ``W theta_hat - F[F_a]`` (composite), ``W
    (theta_hat - theta)`` (oracle: simulation only), zero otherwise."""
    theta_hat = estimate.theta_hat
    count = theta_hat.shape[0]
    prediction_error = np.zeros(3)
    if params.mode == EstimatorMode.COMPOSITE:
        for r in range(3):
            total = -estimate.filtered_force[r]
            for c in range(count):
                total += prediction[r, c] * theta_hat[c]
            prediction_error[r] = total
    elif params.mode == EstimatorMode.ORACLE:
        # Simulation only: the true parameters are known here and nowhere else.
        for r in range(3):
            total = 0.0
            for c in range(count):
                total += prediction[r, c] * (theta_hat[c] - params.theta_true[c])
            prediction_error[r] = total
    return prediction_error


# Plain jit, not inlined into each law's step: its arguments do not name the law, so it
# compiles once for every law (25 s of CPU less a law) and the step ran no slower.
@jit
def update_estimate(
    params, period, first_sample, estimate, work, terms, pose_rate, regressor, sliding,
    applied_force,
):  # fmt: skip
    """Advance the estimator by one sample; returns the prediction error ``e_1`` (3,) (N).

    Parameters
    ----------
    params : EstimatorParams
    period : float
        Control period (s).
    first_sample : bool
        True at the run's first sample (the trapezoidal filters then start from the current
        regressors).
    estimate : EstimatorState
        Updated in place.
    work : EstimatorWork
        Scratch arrays (overwritten).
    terms : StateTerms
        The state terms at the controller's measured ``(X_hat, X_hat_dot)``.
    pose_rate : ndarray, shape (3,)
        ``X_hat_dot``.
    regressor : ndarray, shape (3, n)
        ``Y(q, q_dot, u, u_dot)`` of this sample's control law.
    sliding : ndarray, shape (3,)
        The sliding variable ``r``.
    applied_force : ndarray, shape (3,)
        ``F_a`` held over the last period (N).
    """
    theta_hat = estimate.theta_hat
    gain = estimate.adaptation_gain
    count = theta_hat.shape[0]
    prediction_regressor_into(
        params, period, first_sample, estimate, work, terms, pose_rate, applied_force
    )
    prediction = work.prediction
    prediction_error = prediction_error_of(params, estimate, prediction)
    if params.mode == EstimatorMode.COMPOSITE or params.mode == EstimatorMode.ORACLE:
        norm = spectral_norm(gain, estimate.norm_vector)
        forgetting_rate = params.forgetting * (1.0 - norm / params.gain_bound)
        update_gain_matrix(
            gain, prediction, forgetting_rate, period, work.gain_regressor, work.correction
        )
    # theta_hat_dot = -P (Y^T r + W^T e_1); P is zero on the parameters not estimated.
    drive = np.empty(count)
    for c in range(count):
        total = 0.0
        for r in range(3):
            total += regressor[r, c] * sliding[r] + prediction[r, c] * prediction_error[r]
        drive[c] = total
    for k in range(count):
        step = 0.0
        for c in range(count):
            step += gain[k, c] * drive[c]
        theta_hat[k] -= period * step * params.estimated[k]
    return prediction_error
