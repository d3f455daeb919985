"""Leg cross-coupling (``controller=cross_coupled``, SPEC 15): Sun's position synchronization
of the legs (Sun 2003; Ren, Mills and Sun 2006-2007 on planar parallel manipulators) in the
adaptive law of eqs. 14-15, and its diagonal partner (``cross_coupled_diagonal``).

The leg synchronization error is ``eps_L = L e`` (``L`` the legs' Laplacian,
:func:`~prr_experiments.control.gains.leg_laplacian`), the coupled error
``e*_L = e + beta integral(eps_L)``. The reference velocity
``u = q_d_dot - beta L e - Lambda e*_L`` makes ``r = q_dot - u = e*_L_dot + Lambda e*_L``
exactly, and ``u_dot = q_d_ddot - beta L e_dot - Lambda (e_dot + beta L e)`` needs no
acceleration. The diagonal partner is the same law with ``L`` replaced by
``diag(L) = 2 I``. Derivation, Lyapunov function and limits: ``docs/controllers.md``.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.controller import Controller
from prr_experiments.control.estimator_settings import EstimatorSettings
from prr_experiments.control.gains import diagonal_part, leg_laplacian, per_leg, scalar_gain
from prr_experiments.control.laws.adaptive import adaptive_force, adaptive_law_controller
from prr_experiments.control.registry import register_law
from prr_experiments.robot import PRRRobot


class CouplingIntegral(NamedTuple):
    """``integral(eps_L) dt``, the integral of the leg synchronization error (m s, (3,))."""

    integral: np.ndarray


class CrossCoupledLaw(NamedTuple):
    """The cross-coupled adaptive law's gains (each (3,) unless noted)."""

    K_r: np.ndarray  # N s/m, on the sliding variable r
    K_e: np.ndarray  # N/m, on the coupled error e*_L
    Lambda: np.ndarray  # 1/s, in the reference velocity u
    beta: float  # 1/s, weight of integral(eps_L) in e*_L
    coupling: np.ndarray  # (3, 3) L (cross_coupled) or diag(L) = 2 I (its diagonal partner)

    def new_memory(self) -> CouplingIntegral:
        """The integral at zero (it starts with the run)."""
        return CouplingIntegral(np.zeros(3))


@register_law(CrossCoupledLaw)
@jit(inline=True)
def feedback(params, state, reference, motion, signals):
    """The cross-coupled law's slider forces (N, (3,)).

    Logs ``e*_L`` as ``e*``, ``r`` and, as ``eps``, the paper's synchronization error with
    ``K_C = 1`` (as PD and plain adaptive control log it), so that ``eps`` means the same in
    every run; ``eps_L = L e`` follows from the logged ``e``.
    """
    law = params.law
    beta, lam, coupling = law.beta, law.Lambda, law.coupling
    tracking, tracking_rate = motion.tracking, motion.tracking_rate
    integral = state.law.integral
    out = np.empty((5, 3))  # one allocation for the five vectors
    sync, sync_rate, coupled, ref_rate, ref_accel = out[0], out[1], out[2], out[3], out[4]
    for leg in range(3):
        signals.synchronization_error[leg] = motion.q_dot[leg] - motion.desired_rate_mapped[leg]
        sync[leg] = (
            coupling[leg, 0] * tracking[0]
            + coupling[leg, 1] * tracking[1]
            + coupling[leg, 2] * tracking[2]
        )
        sync_rate[leg] = (
            coupling[leg, 0] * tracking_rate[0]
            + coupling[leg, 1] * tracking_rate[1]
            + coupling[leg, 2] * tracking_rate[2]
        )
    for leg in range(3):
        coupled[leg] = tracking[leg] + beta * integral[leg]  # e*_L
        ref_rate[leg] = motion.q_d_dot[leg] - beta * sync[leg] - lam[leg] * coupled[leg]  # u
        coupled_rate = tracking_rate[leg] + beta * sync[leg]  # e*_L_dot, exactly
        ref_accel[leg] = motion.q_d_ddot[leg] - beta * sync_rate[leg] - lam[leg] * coupled_rate
        integral[leg] += params.period * sync[leg]
    return adaptive_force(
        params, state, motion, law.K_r, law.K_e, coupled, ref_rate, ref_accel, signals
    )


def cross_coupled_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    K_r=18.0,
    K_e=50.4,
    Lambda=0.04,
    beta: float = 0.324,
    estimator: EstimatorSettings | None = None,
    references: np.ndarray | None = None,
    true_theta: np.ndarray | None = None,
    torque_limit=None,
    theta_nominal: np.ndarray | None = None,
    diagonal: bool = False,
) -> Controller:
    """Adaptive control on the leg-cross-coupled error ``e*_L = e + beta integral(L e)``.

    Parameters
    ----------
    K_r, K_e, Lambda
        The adaptive law's gains (diagonal; scalars or 3 values; N s/m, N/m, 1/s); defaults
        the paper's.
    beta : float
        The coupling weight (1/s, ``>= 0``; 0 is plain adaptive control bit for bit). Default
        ``1 / (3 Gamma)`` at the paper's ``Gamma = 1.03 s``: on the legs' differential modes
        (eigenvalue 3 of ``L``) ``e*_L = (1 + 3 beta / s) e`` has its corner where A-S's
        ``e* = e + Gamma eps ~ (1 + Gamma s) e`` has its, at 0.97 rad/s.
    estimator, references, true_theta, torque_limit, theta_nominal
        As for :func:`~prr_experiments.control.as_controller`.
    diagonal : bool
        The diagonal partner: ``L`` replaced by ``diag(L) = 2 I`` (each leg its own integral
        of ``2 e_i``), ``kind`` ``cross_coupled_diagonal``.
    """
    laplacian = leg_laplacian()
    law = CrossCoupledLaw(
        K_r=per_leg("K_r", K_r),
        K_e=per_leg("K_e", K_e),
        Lambda=per_leg("Lambda", Lambda),
        beta=scalar_gain("beta", beta, "1/s"),
        coupling=diagonal_part(laplacian) if diagonal else laplacian,
    )
    kind = "cross_coupled_diagonal" if diagonal else "cross_coupled"
    return adaptive_law_controller(
        kind, model, law, control_rate, estimator, references, true_theta, torque_limit,
        theta_nominal,
    )  # fmt: skip
