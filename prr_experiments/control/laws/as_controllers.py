"""The factories of the paper's controller family: adaptive synchronization (A-S, printed or
Lyapunov variant), plain adaptive control (``Gamma = 0``) and the gain-matched plain adaptive
controller (SPEC 14)."""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from prr_experiments.control.controller import Controller
from prr_experiments.control.estimator_settings import EstimatorSettings
from prr_experiments.control.gains import matched_adaptive_gains
from prr_experiments.control.laws.adaptive import adaptive_law_controller, sync_gains
from prr_experiments.control.laws.as_lyapunov import LyapunovASLaw
from prr_experiments.control.laws.as_printed import ACCEL_ESTIMATES, PrintedASLaw
from prr_experiments.robot import PRRRobot

VARIANTS = ("printed", "lyapunov")


def _as_law(gains, variant: str, accel_estimate: str, accel_filter_rate: float):
    """The law record of the A-S ``variant`` (checked)."""
    if accel_estimate not in ACCEL_ESTIMATES:
        raise ValueError(
            f"accel_estimate = {accel_estimate!r} is not allowed; allowed: {list(ACCEL_ESTIMATES)}"
        )
    if not (math.isfinite(accel_filter_rate) and accel_filter_rate > 0):
        raise ValueError(
            f"accel_filter_rate = {accel_filter_rate!r} is not allowed: it must be > 0 (rad/s)"
        )
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r} is not allowed; allowed: {list(VARIANTS)}")
    if variant == "lyapunov":
        return LyapunovASLaw(gains)
    return PrintedASLaw(gains, int(ACCEL_ESTIMATES[accel_estimate]), float(accel_filter_rate))


def as_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    K_r=18.0,
    K_e=50.4,
    Gamma=1.03,
    Lambda=0.04,
    K_C=1.0,
    estimator: EstimatorSettings | None = None,
    references: np.ndarray | None = None,
    true_theta: np.ndarray | None = None,
    torque_limit=None,
    variant: str = "printed",
    accel_estimate: str = "desired",
    accel_filter_rate: float = 10_000.0,
    theta_nominal: np.ndarray | None = None,
) -> Controller:
    """Adaptive synchronization control, paper eqs. 8-18, with the SPEC 5.2 resolutions.

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C
        The paper's gains (diagonal; scalars or 3 values): ``K_r`` (N s/m) on the sliding
        variable, ``K_e`` (N/m) on the coupled error, ``Gamma`` (s) the weight of the
        synchronization error, ``Lambda`` (1/s), ``K_C`` the coupling gain. Defaults are the
        paper's (``K_C`` is not given: identity).
    estimator : EstimatorSettings, optional
        Default: composite BGF with :class:`EstimatorSettings` defaults.
    references : ndarray, shape (n, 9), optional
        The reference the controller will track, to scale ``P(0)`` by regressor column RMS
        (needed unless ``estimator.initial_gain`` is given or the mode is ``none``).
    true_theta : ndarray, shape (6,), optional
        The plant's true parameters, required by (and only used by) the ``oracle`` mode.
    variant : {"printed", "lyapunov"}
        ``printed``: eqs. 10-12 as printed (SPEC 5.2); ``lyapunov``: ``e* = e + Gamma int(eps)``
        with a reference velocity for which the Lyapunov argument holds exactly
        (``docs/controllers.md``).
    accel_estimate : {"desired", "filtered_difference"}
        The joint acceleration in ``u_dot`` (printed variant): ``desired`` uses ``q_d_ddot``
        (default); ``filtered_difference`` a backward difference of the measured velocity
        filtered at ``accel_filter_rate`` (rad/s). Stability limits: ``docs/controllers.md``.
    theta_nominal : ndarray, shape (6,), optional
        The controller's nominal parameters, its starting ``theta_hat`` (default
        ``model.theta``; a model error gives others).
    """
    law = _as_law(
        sync_gains(K_r, K_e, Gamma, Lambda, K_C), variant, accel_estimate, accel_filter_rate
    )
    return adaptive_law_controller(
        "as", model, law, control_rate, estimator, references, true_theta, torque_limit,
        theta_nominal,
    )  # fmt: skip


def adaptive_controller(model: PRRRobot, **as_keywords) -> Controller:
    """Plain adaptive control: the A-S controller with ``Gamma = 0`` (no synchronization term).

    The keywords are :func:`as_controller`'s but ``Gamma``. The only difference from A-S is
    ``e* = e``, which keeps the comparison clean (SPEC 5.2).
    """
    if "Gamma" in as_keywords:
        raise TypeError("adaptive_controller has Gamma = 0 by definition; use as_controller")
    controller = as_controller(model, Gamma=0.0, **as_keywords)
    return dataclasses.replace(controller, kind="adaptive")


def adaptive_matched_controller(
    model: PRRRobot, K_r=18.0, K_e=50.4, Gamma=1.03, Lambda=0.04, K_C=1.0, **as_keywords
) -> Controller:
    """Plain adaptive control with the ``e_dot`` and ``e`` gains of the A-S controller of these
    gains (:func:`~prr_experiments.control.gains.matched_adaptive_gains`): the gain-matched
    ablation of SPEC 14.

    The arguments are the A-S gains (defaults: the paper's); the controller runs plain
    adaptive control (``Gamma = 0``) with ``K_r'``, ``Lambda'`` and ``K_e' = K_e``. ``K_C``
    only scales the logged synchronization error, as for :func:`adaptive_controller`. The
    other keywords are those of :func:`as_controller` (not ``variant``: the matching is derived
    for the printed law).
    """
    if "variant" in as_keywords:
        raise TypeError("adaptive_matched_controller has no 'variant': it is plain adaptive")
    matched = matched_adaptive_gains(K_r, K_e, Gamma, Lambda, K_C)
    controller = as_controller(model, Gamma=0.0, K_C=K_C, **matched, **as_keywords)
    return dataclasses.replace(controller, kind="adaptive_matched")
