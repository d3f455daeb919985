"""The A-S variant whose Lyapunov argument holds exactly (``controller.variant=lyapunov``,
``docs/controllers.md``): ``e* = e + Gamma sigma`` with ``sigma`` the integral of ``eps``."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.laws.adaptive import (
    SyncGains,
    adaptive_force,
    synchronization_error_into,
)
from prr_experiments.control.registry import register_law
from prr_experiments.robot.linalg import mat_vec


class SyncIntegral(NamedTuple):
    """``sigma``, the integral of the synchronization error (3,)."""

    sigma: np.ndarray


class LyapunovASLaw(NamedTuple):
    """The Lyapunov A-S law's gains."""

    gains: SyncGains

    def new_memory(self) -> SyncIntegral:
        """``sigma`` at zero (the first sample sets it to ``K_C e``)."""
        return SyncIntegral(np.zeros(3))


@register_law(LyapunovASLaw)
@jit(inline=True)
def feedback(params, state, reference, motion, signals):
    """The Lyapunov A-S law's slider forces (N, (3,)).

    The reference velocity ``u = (I + K_B)^-1 (q_d_dot + K_B J_P X_d_dot - Lambda e*)``,
    ``K_B = Gamma K_C``, needs only ``q``, so ``r = q_dot - u`` satisfies
    ``(I + K_B) r = e*_dot + Lambda e*`` exactly and ``u_dot`` needs no acceleration.
    """
    gains = params.law.gains
    gamma, lam, sync_gain = gains.Gamma, gains.Lambda, gains.K_C
    eps = synchronization_error_into(sync_gain, motion, signals)
    tracking, tracking_rate = motion.tracking, motion.tracking_rate
    jac, jac_rate = motion.jacobian, motion.jacobian_rate
    sigma = state.law.sigma
    if state.samples[0] == 0:
        # sigma integrates eps = K_C (e_dot + ...): start it at K_C e so that an initial
        # error is not frozen into e* (with a resting reference sigma = K_C e exactly).
        for leg in range(3):
            sigma[leg] = sync_gain[leg] * tracking[leg]
    coupled = tracking + gamma * sigma
    coupling = gamma * sync_gain
    ref_rate = (motion.q_d_dot + coupling * mat_vec(jac, reference.rate) - lam * coupled) / (
        1.0 + coupling
    )
    coupled_rate = tracking_rate + gamma * eps
    ref_accel = (
        motion.q_d_ddot
        + coupling * (mat_vec(jac_rate, reference.rate) + mat_vec(jac, reference.accel))
        - lam * coupled_rate
    ) / (1.0 + coupling)
    for leg in range(3):
        sigma[leg] += params.period * eps[leg]
    return adaptive_force(
        params, state, motion, gains.K_r, gains.K_e, coupled, ref_rate, ref_accel, signals
    )
