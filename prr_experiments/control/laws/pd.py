"""Joint-space PD with nominal-model feedforward (SPEC 5.1): ``F_a = -K_p e - K_d e_dot``
(+ the nominal inverse dynamics of the reference)."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control.assembly import controller_params, nominal_theta
from prr_experiments.control.controller import Controller
from prr_experiments.control.estimator_settings import unused_estimator
from prr_experiments.control.gains import per_leg
from prr_experiments.control.registry import register_law
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.dynamics import inertia_basis_into, slider_force_into


class PDLaw(NamedTuple):
    """Joint-space PD (diagonal gains)."""

    K_p: np.ndarray  # N/m
    K_d: np.ndarray  # N s/m
    feedforward: bool  # add the nominal inverse dynamics of the reference

    def new_memory(self) -> PDMemory:
        """PD's memory at the start of a run (none)."""
        return PDMemory()


class PDMemory(NamedTuple):
    """PD remembers nothing between samples."""


@register_law(PDLaw)
@jit(inline=True)
def feedback(params, state, reference, motion, signals):
    """Slider forces of joint-space PD (N, (3,)): :func:`pd_force` of ``params.law``."""
    return pd_force(params.law, state.law, params, state, reference, motion, signals)


@jit(inline=True)
def pd_force(law, memory, params, state, reference, motion, signals):
    """Slider forces of the PD law ``law`` (N, (3,)); ``memory`` is its (empty) memory.

    ``e*`` is logged as ``e``, ``r`` as 0 and ``eps`` with ``K_C = 1`` (its definition). The
    law is an argument so that a law built on PD (``contouring.py``) can run it.
    """
    tracking, tracking_rate = motion.tracking, motion.tracking_rate
    for leg in range(3):
        signals.synchronization_error[leg] = motion.q_dot[leg] - motion.desired_rate_mapped[leg]
        signals.coupled_error[leg] = tracking[leg]
        signals.sliding_variable[leg] = 0.0
    force = -law.K_p * tracking - law.K_d * tracking_rate
    if law.feedforward:
        desired = state.work.desired_terms
        inertia_basis_into(desired)
        feedforward = np.empty(3)
        slider_force_into(
            desired, params.theta_nominal, reference.rate, reference.accel, feedforward
        )
        force += feedforward
    return force


def pd_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    K_p=2.0e5,
    K_d=2.0e3,
    feedforward: bool = True,
    torque_limit=None,
    theta_nominal: np.ndarray | None = None,
) -> Controller:
    """Joint-space PD, ``F_a = -K_p e - K_d e_dot`` (+ nominal inverse dynamics of the reference).

    ``theta_nominal`` (6,): the parameters of the feedforward (default ``model.theta``; a model
    error gives others).

    Default gains (``K_p = 2e5 N/m``, ``K_d = 2e3 N s/m``) give each 22.1 kg (reflected) slider
    a natural frequency of 95 rad/s (15 Hz) with damping ratio 0.48: stable on the paper's move
    at 2.5-40 kHz (see ``docs/controllers.md``). They are ours, not the paper's.
    """
    law = PDLaw(per_leg("K_p", K_p), per_leg("K_d", K_d), bool(feedforward))
    theta = nominal_theta(model, theta_nominal)
    params = controller_params(model, law, control_rate, torque_limit, theta, unused_estimator())
    return Controller("pd", model, params)
