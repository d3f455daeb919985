"""Adaptive synchronization control with eqs. 10-12 as printed (SPEC 5.2): ``e* = e + Gamma
eps``, ``u = q_d_dot - Gamma e_dot - Lambda e*``; plain adaptive control is ``Gamma = 0``.

``u_dot`` needs ``q_ddot``, which no sensor gives: by default ``q_d_ddot`` stands in for it (the
error accelerations taken as zero), or a filtered backward difference of the measured velocity
(``docs/controllers.md`` gives both limits).
"""

from __future__ import annotations

import math
from enum import IntEnum
from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.filters import backward_difference, low_pass
from prr_experiments.control.laws.adaptive import (
    SyncGains,
    adaptive_force,
    synchronization_error_into,
)
from prr_experiments.control.registry import register_law


class AccelerationEstimate(IntEnum):
    """The joint acceleration in ``u_dot`` of the printed A-S law (SPEC 5.2)."""

    DESIRED = 0  # q_ddot taken as q_d_ddot (error accelerations zero)
    FILTERED_DIFFERENCE = 1  # filtered backward difference of the measured q_dot


ACCEL_ESTIMATES = {estimate.name.lower(): estimate for estimate in AccelerationEstimate}


class AccelerationFilter(NamedTuple):
    """The filtered-difference acceleration estimate's memory (unused with ``DESIRED``)."""

    previous_q_dot: np.ndarray  # (3,) the last measured q_dot (m/s)
    estimate: np.ndarray  # (3,) the filtered q_ddot estimate (m/s^2)


class PrintedASLaw(NamedTuple):
    """The printed A-S law's gains and its acceleration estimate."""

    gains: SyncGains
    acceleration_estimate: int  # AccelerationEstimate
    acceleration_filter_rate: float  # rad/s, FILTERED_DIFFERENCE only

    def new_memory(self) -> AccelerationFilter:
        """The filter at rest."""
        return AccelerationFilter(np.zeros(3), np.zeros(3))


@jit(inline=True)
def printed_reference(
    gamma, lam, sync_gain, tracking, tracking_rate, eps, q_d_dot, q_d_ddot, accel, sync_accel
):
    """Eqs. 10-12 as printed for one leg: ``(e*, u, u_dot)``.

    ``e* = e + Gamma eps``, ``u = q_d_dot - Gamma e_dot - Lambda e*`` and
    ``u_dot = q_d_ddot - Gamma (q_ddot - q_d_ddot) - Lambda (e_dot + Gamma eps_dot)`` with
    ``q_ddot`` estimated by ``accel`` and ``eps_dot = K_C sync_accel``, ``sync_accel`` being
    ``accel - d/dt(J_P(X_hat)) X_d_dot - J_P(X_hat) X_d_ddot``. The step and the feedback
    decomposition (:mod:`prr_experiments.control.decomposition`) both use this.
    """
    coupled = tracking + gamma * eps  # e* (eq. 10)
    ref_rate = q_d_dot - gamma * tracking_rate - lam * coupled  # u (eq. 11)
    sync_rate = sync_gain * sync_accel
    coupled_rate = tracking_rate + gamma * sync_rate
    ref_accel = q_d_ddot - gamma * (accel - q_d_ddot) - lam * coupled_rate
    return coupled, ref_rate, ref_accel


@jit(inline=True)
def filtered_acceleration(law, memory, period, first, q_dot):
    """``q_ddot`` estimate: backward difference of the measured velocity through a first-order
    filter of rate ``acceleration_filter_rate`` (zero at the first sample, which is at rest);
    updates the filter in ``memory``."""
    alpha = math.exp(-law.acceleration_filter_rate * period)
    estimate = np.empty(3)
    for leg in range(3):
        raw = backward_difference(q_dot[leg], memory.previous_q_dot[leg], period, first)
        value = low_pass(memory.estimate[leg], raw, alpha)
        memory.estimate[leg] = value
        memory.previous_q_dot[leg] = q_dot[leg]
        estimate[leg] = value
    return estimate


@register_law(PrintedASLaw)
@jit(inline=True)
def feedback(params, state, reference, motion, signals):
    """The printed A-S law's slider forces (N, (3,)): :func:`printed_force` of ``params.law``."""
    return printed_force(params.law, state.law, params, state, reference, motion, signals)


@jit(inline=True)
def printed_force(law, memory, params, state, reference, motion, signals):
    """The slider forces (N, (3,)) of the printed A-S law ``law`` with its ``memory``.

    The law is an argument so that a law built on plain adaptive control (``contouring.py``)
    can run it.
    """
    gains = law.gains
    eps = synchronization_error_into(gains.K_C, motion, signals)
    accel = motion.q_d_ddot
    if law.acceleration_estimate == AccelerationEstimate.FILTERED_DIFFERENCE:
        first = state.samples[0] == 0
        accel = filtered_acceleration(law, memory, params.period, first, motion.q_dot)
    rate, pose_accel = reference.rate, reference.accel
    jac, jac_rate = motion.jacobian, motion.jacobian_rate
    out = np.empty((3, 3))  # one allocation for the three results
    coupled, ref_rate, ref_accel = out[0], out[1], out[2]
    for leg in range(3):
        along = (
            jac_rate[leg, 0] * rate[0]
            + jac_rate[leg, 1] * rate[1]
            + jac_rate[leg, 2] * rate[2]
            + jac[leg, 0] * pose_accel[0]
            + jac[leg, 1] * pose_accel[1]
            + jac[leg, 2] * pose_accel[2]
        )
        coupled[leg], ref_rate[leg], ref_accel[leg] = printed_reference(
            gains.Gamma[leg],
            gains.Lambda[leg],
            gains.K_C[leg],
            motion.tracking[leg],
            motion.tracking_rate[leg],
            eps[leg],
            motion.q_d_dot[leg],
            motion.q_d_ddot[leg],
            accel[leg],
            accel[leg] - along,
        )
    return adaptive_force(
        params, state, motion, gains.K_r, gains.K_e, coupled, ref_rate, ref_accel, signals
    )
