"""What every adaptive law shares (paper eqs. 14-18): the A-S gains' record, the
synchronization error of eq. 8, the adaptive force ``F_a = Y(q, q_dot, u, u_dot) theta_hat -
K_r r - K_e e*`` from a law's ``(e*, u, u_dot)``, and the factory of a controller around an
adaptive law (its estimator and ``P(0)`` scaling)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.assembly import controller_params, nominal_theta
from prr_experiments.control.controller import Controller
from prr_experiments.control.estimator_settings import EstimatorSettings, estimator_params
from prr_experiments.control.gains import per_leg
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.dynamics import friction_regressor_into, regressor_into
from prr_experiments.robot.geometry import N_PARAMETERS


class SyncGains(NamedTuple):
    """Adaptive synchronization gains (diagonals; paper eqs. 8-15)."""

    K_r: np.ndarray  # N s/m, on the sliding variable r
    K_e: np.ndarray  # N/m, on the coupled error e*
    Gamma: np.ndarray  # s, weight of the synchronization error in e*
    Lambda: np.ndarray  # 1/s, in the reference velocity u
    K_C: np.ndarray  # coupling gain of eps (dimensionless)


def sync_gains(K_r, K_e, Gamma, Lambda, K_C) -> SyncGains:
    """The A-S gains checked (each a scalar or one value per leg; ``Gamma >= 0``, the rest
    ``> 0``)."""
    return SyncGains(
        K_r=per_leg("K_r", K_r),
        K_e=per_leg("K_e", K_e),
        Gamma=per_leg("Gamma", Gamma, positive=False),
        Lambda=per_leg("Lambda", Lambda),
        K_C=per_leg("K_C", K_C),
    )


@jit(inline=True)
def synchronization_error_into(sync_gain, motion, signals):
    """The paper's synchronization error (eq. 8) into ``signals``, and returned:
    ``eps = K_C (e_dot + J_P (J_P^-1 - J_Pd^-1) q_d_dot) = K_C (q_dot - J_P(X_hat) X_d_dot)``."""
    eps = signals.synchronization_error
    for leg in range(3):
        eps[leg] = sync_gain[leg] * (motion.q_dot[leg] - motion.desired_rate_mapped[leg])
    return eps


@jit(inline=True)
def adaptive_force(params, state, motion, K_r, K_e, coupled, ref_rate, ref_accel, signals):
    """Eqs. 12 and 15: ``r = q_dot - u`` and ``F_a = Y(q, q_dot, u, u_dot) theta_hat - K_r r -
    K_e e*`` (N, (3,)); logs ``e*`` and ``r`` and leaves the regressor in ``state.work`` for
    the estimator."""
    sliding = signals.sliding_variable
    for leg in range(3):
        sliding[leg] = motion.q_dot[leg] - ref_rate[leg]  # r (eq. 12, first line)
        signals.coupled_error[leg] = coupled[leg]
    regressor = state.work.regressor
    regressor_into(state.work.measured_terms, ref_rate, ref_accel, regressor)
    if regressor.shape[1] > N_PARAMETERS:
        # Friction at the reference velocity u, as the inertial part (Slotine and Li).
        friction_regressor_into(ref_rate, params.estimator.coulomb_velocity, regressor)
    theta_hat = state.estimator.theta_hat
    force = np.empty(3)
    for leg in range(3):
        model = 0.0
        for c in range(theta_hat.shape[0]):
            model += regressor[leg, c] * theta_hat[c]
        # eq. 15
        force[leg] = model - K_r[leg] * sliding[leg] - K_e[leg] * coupled[leg]
    return force


def adaptive_law_controller(
    kind: str,
    model: PRRRobot,
    law: NamedTuple,
    control_rate: float,
    estimator: EstimatorSettings | None,
    references: np.ndarray | None,
    true_theta: np.ndarray | None,
    torque_limit,
    theta_nominal: np.ndarray | None,
) -> Controller:
    """A controller running the adaptive ``law`` with the composite estimator (SPEC 5.3).

    Parameters
    ----------
    kind : str
        The controller's name in outputs.
    law : NamedTuple
        The law's record (checked).
    estimator : EstimatorSettings, optional
        Default: composite BGF with :class:`EstimatorSettings` defaults.
    references : ndarray, shape (n, 9), optional
        The reference the controller will track, to scale ``P(0)`` by regressor column RMS.
    true_theta : ndarray, shape (6,), optional
        The plant's true parameters, for the ``oracle`` estimator only.
    theta_nominal : ndarray, shape (6,), optional
        The controller's nominal parameters (default ``model.theta``).
    """
    estimator = EstimatorSettings() if estimator is None else estimator
    theta = nominal_theta(model, theta_nominal, estimator.parameter_count)
    settings = estimator_params(estimator, model, references, true_theta, theta)
    params = controller_params(model, law, control_rate, torque_limit, theta, settings)
    return Controller(kind, model, params, estimator)
