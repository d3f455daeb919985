"""Named records of the compiled controller: its settings, its memory, its scratch space and
its per-sample signals.

A controller step is a nopython call on these ``NamedTuple``s of arrays (numba compiles and
caches them like structs). ``ControllerParams`` never changes during a run; its ``law`` field
is the control law's own record (:mod:`prr_experiments.control.laws`), whose *type* selects the
law's compiled feedback (:mod:`prr_experiments.control.registry`). ``ControllerState`` is what
the controller remembers between samples (updated in place; every run starts from a fresh
one), with ``work``, scratch arrays each step overwrites; ``ControlSignals`` is one sample's
output. All vectors over the legs have shape (3,), over the parameters ``theta`` shape (n,):
n = 6 (``PARAMETER_NAMES``), or 12 when an adaptive controller also estimates per-leg friction
(``ESTIMABLE_PARAMETER_NAMES``); every (6,) below is (n,) then, every (3, 6) is (3, n).
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np

from prr_experiments.robot.records import GeometryRecord, StateTerms


class EstimatorMode(IntEnum):
    """Parameter adaptation (SPEC 5.3)."""

    NONE = 0  # theta_hat stays nominal
    GRADIENT = 1  # tracking term only, P = P(0)
    COMPOSITE = 2  # prediction error from filtered signals
    ORACLE = 3  # prediction error from the true parameters: simulation only


class ControlStatus(IntEnum):
    """Outcome of one controller step."""

    OK = 0
    FK_FAILED = 1  # the controller's forward kinematics did not converge
    REFERENCE_UNREACHABLE = 2
    SINGULAR = 3  # J_P singular at the controller's pose estimate


class EstimatorParams(NamedTuple):
    """Bounded-gain-forgetting composite estimator (SPEC 5.3)."""

    mode: int  # EstimatorMode
    estimated: np.ndarray  # (6,) 1 for each adapted entry of theta, else 0
    initial_gain: np.ndarray  # (6,) diagonal of P(0), zero where not estimated
    filter_rate: float  # lambda_f (1/s)
    forgetting: float  # lambda_0 (1/s)
    gain_bound: float  # k_0
    theta_true: np.ndarray  # (n,) the plant's parameters, ORACLE only (nan otherwise)
    coulomb_velocity: float  # v_c of the friction columns' tanh(v / v_c) (m/s), n = 12 only


class ControllerParams(NamedTuple):
    """Everything a controller step reads and never writes.

    ``geometry`` and ``theta_nominal`` are the controller's *model* of the robot; it never sees
    the plant's. ``law`` is the control law's record (its gains and options); ``estimator`` is
    read by the adaptive laws (``mode`` NONE for the others).
    """

    law: NamedTuple  # a law record of prr_experiments.control.laws (PDLaw, PrintedASLaw, ...)
    period: float  # control period T (s)
    transmission_ratio: float  # 2 pi / l: F_a = ratio * tau (rad/m)
    torque_limit: np.ndarray  # (3,) N*m, inf for none
    fk_tolerance: float  # Newton tolerance of the forward kinematics (m)
    geometry: GeometryRecord
    theta_nominal: np.ndarray  # (6,)
    estimator: EstimatorParams


class EstimatorState(NamedTuple):
    """What the estimator remembers between samples (filters act on (3, 6) regressors)."""

    theta_hat: np.ndarray  # (6,)
    adaptation_gain: np.ndarray  # (6, 6) P
    norm_vector: np.ndarray  # (6,) power-iteration vector for ||P||
    filtered_momentum: np.ndarray  # F[Y_H]
    filtered_coriolis: np.ndarray  # F[Y_T]
    filtered_friction: np.ndarray  # F[Y_v]
    previous_momentum: np.ndarray  # Y_H at the previous sample (trapezoidal filter input)
    previous_coriolis: np.ndarray  # Y_T at the previous sample
    previous_friction: np.ndarray  # Y_v at the previous sample
    filtered_force: np.ndarray  # (3,) F[F_a]


class EstimatorWork(NamedTuple):
    """Scratch arrays each estimator update overwrites (so that it allocates none); their
    contents mean nothing between samples."""

    momentum: np.ndarray  # (3, n) this sample's Y_H (H q_dot = Y_H theta)
    coriolis: np.ndarray  # (3, n) Y_T (C^T q_dot = Y_T theta)
    friction: np.ndarray  # (3, n) Y_v (F_v q_dot = Y_v theta)
    prediction: np.ndarray  # (3, n) W
    gain_regressor: np.ndarray  # (n, 3) P W^T
    correction: np.ndarray  # (n, n)


class ControllerWork(NamedTuple):
    """Scratch arrays each step overwrites (kept so that a step allocates none of them)."""

    desired_terms: StateTerms  # the terms at the reference (X_d, X_d_dot)
    measured_terms: StateTerms  # the terms at the measured (X_hat, X_hat_dot)
    regressor: np.ndarray  # (3, n) this sample's Y(q, q_dot, u, u_dot)
    estimator: EstimatorWork


class ControllerState(NamedTuple):
    """What a controller remembers between samples; every run starts from a fresh one.

    ``law`` is the law's own memory record (an integral, a filter; an empty record for a law
    without memory); ``work`` is scratch space, not memory.
    """

    samples: np.ndarray  # (1,) int64: samples computed so far
    pose_estimate: np.ndarray  # its own forward-kinematics pose (warm start)
    applied_force: np.ndarray  # F_a commanded at the last sample (N)
    law: NamedTuple
    estimator: EstimatorState
    work: ControllerWork


class ReferenceSample(NamedTuple):
    """The desired platform motion at one sample."""

    pose: np.ndarray  # X_d (m, m, rad)
    rate: np.ndarray  # X_d_dot
    accel: np.ndarray  # X_d_ddot


class JointMotion(NamedTuple):
    """The joint-space motion one sample's control law works on (each (3,) unless noted)."""

    q: np.ndarray  # measured q (m)
    q_dot: np.ndarray  # measured q_dot (m/s)
    q_d_dot: np.ndarray  # desired q_dot
    q_d_ddot: np.ndarray  # desired q_ddot (m/s^2)
    tracking: np.ndarray  # e = q - q_d (m)
    tracking_rate: np.ndarray  # e_dot
    desired_rate_mapped: np.ndarray  # J_P(X_hat) X_d_dot: the desired platform rate in joints
    pose_rate: np.ndarray  # X_hat_dot = J_P^-1 q_dot, the controller's platform rate
    jacobian: np.ndarray  # (3, 3) J_P at the controller's pose estimate
    jacobian_rate: np.ndarray  # (3, 3) its rate


class ControlSignals(NamedTuple):
    """One sample's output of a controller step (each (3,), SI units)."""

    torque: np.ndarray  # motor torques after saturation (N*m)
    force: np.ndarray  # slider forces F_a (N)
    q_desired: np.ndarray  # q_d (m)
    q_dot_desired: np.ndarray  # q_d_dot (m/s)
    tracking_error: np.ndarray  # e = q - q_d
    synchronization_error: np.ndarray  # eps
    coupled_error: np.ndarray  # e*
    sliding_variable: np.ndarray  # r
    pose_estimate: np.ndarray  # the controller's forward-kinematics pose
    prediction_error: np.ndarray  # e_1 of the composite estimator (N)


def new_signals() -> ControlSignals:
    """Zeroed signals for one sample."""
    return ControlSignals(*(np.zeros(3) for _ in ControlSignals._fields))
