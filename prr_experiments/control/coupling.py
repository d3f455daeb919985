"""The part of every law's feedback force that couples the legs (SPEC 15), recomputed after a
run from its logged signals, as the A-S decomposition (:mod:`.decomposition`) is.

Written on the leg errors, a law's feedback is ``-G_p e - G_v e_dot - G_i integral(e)`` (+
terms without ``e``), and its diagonal partner keeps ``diag(G)``. The coupling part is the law's
feedback minus its partner's at the same controller state; the laws' tests show it equals:

- A-S (printed): the Jacobian-difference term
  ``-(K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot``, the decomposition's
  ``coupling`` (zero for plain adaptive control and the gain-matched partner, ``Gamma = 0``);
- cross-coupled: ``-beta [K_r (C - diag C) e + (K_r Lambda + K_e) (C - diag C) sigma]`` with
  ``C`` the law's coupling (``L``; ``2 I`` for its partner, so 0) and ``sigma`` the integral of
  ``e`` as the law sums it (``period`` times the sum of the errors before the sample);
- contouring: ``-(A - diag A) (K_c e + K_cd e_dot)``, ``A = J_P^-T P J_P^-1`` at the pose
  estimate (0 for its partner);
- PD: 0.

The feedback force is the law's force without its model or feedforward term: ``-K_r r - K_e e*``
of an adaptive law (its logged ``r`` and ``e*``), ``-K_p e - K_d e_dot`` of PD, plus the
contouring correction that a contouring law applies. ``e`` and ``e_dot`` are the controller's,
from its measurements (``q_measured - q_d``, ``q_dot_measured - q_d_dot``). Forces in N, (n, 3).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.controller import Controller
from prr_experiments.control.decomposition import FeedbackParts, feedback_parts
from prr_experiments.control.gains import diagonal_part
from prr_experiments.control.laws.as_printed import PrintedASLaw
from prr_experiments.control.laws.contouring import ContouringLaw, path_projection
from prr_experiments.control.laws.cross_coupled import CrossCoupledLaw
from prr_experiments.control.laws.pd import PDLaw
from prr_experiments.robot.kinematics import inverse3_into, jacobian_into


class CouplingParts(NamedTuple):
    """A run's feedback force and the part of it that couples the legs (N), each (n, 3).

    Rows where the controller's model could not be evaluated are NaN.
    """

    feedback: np.ndarray
    coupling: np.ndarray


def _adaptive_feedback(K_r: np.ndarray, K_e: np.ndarray, result) -> np.ndarray:
    """``-K_r r - K_e e*`` (N, (n, 3)) from the run's logged ``r`` and ``e*``."""
    return -K_r * result.sliding_variable - K_e * result.coupled_error


def _errors(result) -> tuple[np.ndarray, np.ndarray]:
    """The controller's ``e`` and ``e_dot`` (m, m/s; (n, 3) each), as its law saw them."""
    return result.tracking_error, result.q_dot_measured - result.q_dot_desired


def _pd_feedback(law: PDLaw, result) -> np.ndarray:
    tracking, tracking_rate = _errors(result)
    return -law.K_p * tracking - law.K_d * tracking_rate


def error_integral(tracking_error: np.ndarray, period: float) -> np.ndarray:
    """``sigma``, the integral of ``e`` as a law sums it: at sample ``k``, ``period`` times the
    sum of the errors of the samples before ``k`` (m s, (n, 3); zero at the first sample)."""
    summed = np.cumsum(tracking_error, axis=0) * period
    return np.vstack([np.zeros((1, 3)), summed[:-1]])


def _cross_coupled_parts(law: CrossCoupledLaw, period: float, result) -> CouplingParts:
    tracking, _ = _errors(result)
    off = law.coupling - diagonal_part(law.coupling)  # what couples the legs
    sigma = error_integral(tracking, period)
    position = law.K_r * law.Lambda + law.K_e
    coupling = -law.beta * (law.K_r * (tracking @ off.T) + position * (sigma @ off.T))
    return CouplingParts(_adaptive_feedback(law.K_r, law.K_e, result), coupling)


@jit
def _contour_parts_into(geometry, law, logged, out):
    """Fill ``out`` (2, n, 3): the correction the law applies and its inter-leg part, per
    sample, ``-A (K_c e + K_cd e_dot)`` (or only ``diag A``, for the partner) and
    ``-(A - diag A) (K_c e + K_cd e_dot)`` (0 for the partner); NaN where ``J_P`` is singular.

    ``logged``: references (n, 9), the measured ``q``, the pose estimate, ``e``, ``e_dot``.
    """
    references, q, pose_estimate, tracking, tracking_rate = logged
    jac = np.empty((3, 3))
    inverse = np.empty((3, 3))
    gain = np.empty((3, 3))
    for k in range(q.shape[0]):
        pose = pose_estimate[k]
        if jacobian_into(geometry, pose, q[k], jac) == 0.0 or inverse3_into(jac, inverse) == 0.0:
            out[:, k, :] = np.nan
            continue
        projection = path_projection(references[k, 3:6], law.v_min)
        for i in range(3):
            for j in range(3):
                value = 0.0  # A_ij = sum_ab M_ai P_ab M_bj, M = J_P^-1 (rows x, y)
                for a in range(2):
                    for b in range(2):
                        value += inverse[a, i] * projection[a, b] * inverse[b, j]
                gain[i, j] = value
        for i in range(3):
            full = 0.0
            for j in range(3):
                full -= gain[i, j] * (law.K_c * tracking[k, j] + law.K_cd * tracking_rate[k, j])
            own = -gain[i, i] * (law.K_c * tracking[k, i] + law.K_cd * tracking_rate[k, i])
            out[0, k, i] = own if law.diagonal else full
            out[1, k, i] = 0.0 if law.diagonal else full - own


def _contouring_parts(controller: Controller, result, references: np.ndarray) -> CouplingParts:
    law = controller.params.law
    tracking, tracking_rate = _errors(result)
    logged = tuple(
        np.ascontiguousarray(values, dtype=float)
        for values in (
            references[: result.time.size],
            result.q_measured,
            result.pose_estimate,
            tracking,
            tracking_rate,
        )
    )
    out = np.empty((2, result.time.size, 3))
    _contour_parts_into(controller.params.geometry, law, logged, out)
    base = law.base
    if isinstance(base, PDLaw):
        base_feedback = _pd_feedback(base, result)
    else:
        base_feedback = _adaptive_feedback(base.gains.K_r, base.gains.K_e, result)
    return CouplingParts(base_feedback + out[0], out[1])


def coupling_parts(
    controller: Controller,
    result,
    references: np.ndarray,
    decomposition: FeedbackParts | None = None,
) -> CouplingParts | None:
    """The feedback force of a run of ``controller`` and its inter-leg part (module docstring).

    Parameters
    ----------
    controller : Controller
        The controller of the run (its law's record: gains, coupling, base).
    result : SimulationResult
        The run: ``tracking_error``, ``q_dot_measured``, ``q_dot_desired``,
        ``sliding_variable``, ``coupled_error``, ``q_measured`` and ``pose_estimate`` are read.
    references : numpy.ndarray, shape (n_samples, 9)
        ``X_d, X_d_dot, X_d_ddot`` at the run's samples (at least as many as it logged).
    decomposition : FeedbackParts or None
        The run's A-S decomposition when already computed (printed A-S law only).

    Returns
    -------
    CouplingParts or None
        None for a law whose feedback is not split here (the Lyapunov A-S variant).
    """
    law = controller.params.law
    if isinstance(law, PrintedASLaw):
        parts = decomposition or feedback_parts(controller, result, references)
        return CouplingParts(parts.feedback, parts.coupling)
    if isinstance(law, CrossCoupledLaw):
        return _cross_coupled_parts(law, float(controller.params.period), result)
    if isinstance(law, ContouringLaw):
        return _contouring_parts(controller, result, references)
    if isinstance(law, PDLaw):
        return CouplingParts(_pd_feedback(law, result), np.zeros((result.time.size, 3)))
    return None
