"""What every law's factory shares: the run's period, torque limit and the controller's
nominal parameters, assembled into :class:`~prr_experiments.control.records.ControllerParams`
around the law's own record."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from prr_experiments.control.gains import per_leg
from prr_experiments.control.records import ControllerParams, EstimatorParams
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.geometry import N_PARAMETERS

#: Newton tolerance of the controller's forward kinematics (m).
FK_TOLERANCE = 1e-12


def control_period(control_rate: float) -> float:
    """``1 / control_rate`` (s), refusing a rate that is not a positive number (Hz)."""
    if not (math.isfinite(control_rate) and control_rate > 0):
        raise ValueError(f"control_rate = {control_rate!r} is not allowed: it must be > 0 (Hz)")
    return 1.0 / control_rate


def nominal_theta(model: PRRRobot, theta_nominal, count: int = N_PARAMETERS) -> np.ndarray:
    """The controller's nominal ``theta`` (``count`` entries; the friction ones start at 0)."""
    theta = np.zeros(count)
    theta[:N_PARAMETERS] = (
        model.theta
        if theta_nominal is None
        else np.array(theta_nominal, dtype=float).reshape(-1)[:N_PARAMETERS]
    )
    if theta_nominal is None:
        return theta
    if not np.all(np.isfinite(theta)) or np.any(theta[:5] <= 0) or theta[5] < 0:
        raise ValueError(
            f"theta_nominal = {theta.tolist()} is not allowed: finite, the inertial entries > 0 "
            "and the friction >= 0"
        )
    return theta


def controller_params(
    model: PRRRobot,
    law: NamedTuple,
    control_rate: float,
    torque_limit,
    theta_nominal: np.ndarray,
    estimator: EstimatorParams,
) -> ControllerParams:
    """The compiled settings of a controller running ``law`` on its ``model``.

    ``theta_nominal`` is the controller's nominal ``theta`` (from :func:`nominal_theta`);
    ``torque_limit`` (N*m, one or three values, None for none).
    """
    limits = np.full(3, np.inf) if torque_limit is None else per_leg("torque_limit", torque_limit)
    return ControllerParams(
        law=law,
        period=control_period(control_rate),
        transmission_ratio=float(model.parameters.transmission_ratio),
        torque_limit=limits,
        fk_tolerance=FK_TOLERANCE,
        geometry=model.geometry_record,
        theta_nominal=theta_nominal,
        estimator=estimator,
    )
