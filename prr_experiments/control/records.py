"""Named records of the compiled controller: its settings, its state, its per-sample signals.

A controller step is a nopython call on these ``NamedTuple``s of arrays (numba compiles and
caches them like structs), so the code reads ``params.sync.K_r`` and ``state.estimator.gain``
where it once read offsets into flat vectors. ``ControllerParams`` never changes during a run;
``ControllerState`` is what the controller keeps between samples (its arrays are updated in
place, and every run starts from a fresh one); ``ControlSignals`` is one sample's output.
All vectors over the legs have shape (3,), over the parameters ``theta`` shape (n,): n = 6
(``PARAMETER_NAMES``), or 12 when an adaptive controller also estimates per-leg friction
(``ESTIMABLE_PARAMETER_NAMES``); every (6,) below is (n,) then, every (3, 6) is (3, n).
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np

from prr_experiments.robot.records import Geometry, StateTerms


class ControlLaw(IntEnum):
    """Which control law a controller runs (SPEC 5)."""

    PD = 0  # joint-space PD with nominal feedforward
    AS_PRINTED = 1  # A-S, eqs. 10-12 as printed (plain adaptive: Gamma = 0)
    AS_LYAPUNOV = 2  # A-S with e* = e + Gamma int(eps) (docs/controllers.md)


class EstimatorMode(IntEnum):
    """Parameter adaptation (SPEC 5.3)."""

    NONE = 0  # theta_hat stays nominal
    GRADIENT = 1  # tracking term only, P = P(0)
    COMPOSITE = 2  # prediction error from filtered signals
    ORACLE = 3  # prediction error from the true parameters: simulation only


class AccelerationEstimate(IntEnum):
    """The joint acceleration in ``u_dot`` of the printed A-S law (SPEC 5.2)."""

    DESIRED = 0  # q_ddot taken as q_d_ddot (error accelerations zero)
    FILTERED_DIFFERENCE = 1  # filtered backward difference of the measured q_dot


class ControlStatus(IntEnum):
    """Outcome of one controller step."""

    OK = 0
    FK_FAILED = 1  # the controller's forward kinematics did not converge
    REFERENCE_UNREACHABLE = 2
    SINGULAR = 3  # J_P singular at the controller's pose estimate


class PDGains(NamedTuple):
    """Joint-space PD (diagonal gains)."""

    K_p: np.ndarray  # N/m
    K_d: np.ndarray  # N s/m
    feedforward: bool  # add the nominal inverse dynamics of the reference


class SyncGains(NamedTuple):
    """Adaptive synchronization gains (diagonals; paper eqs. 8-15)."""

    K_r: np.ndarray  # N s/m, on the sliding variable r
    K_e: np.ndarray  # N/m, on the coupled error e*
    Gamma: np.ndarray  # s, weight of the synchronization error in e*
    Lambda: np.ndarray  # 1/s, in the reference velocity u
    K_C: np.ndarray  # coupling gain of eps (dimensionless)
    acceleration_estimate: int  # AccelerationEstimate
    acceleration_filter_rate: float  # rad/s, FILTERED_DIFFERENCE only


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
    the plant's. ``pd`` is read by the PD law only, ``sync`` and ``estimator`` by the A-S laws.
    """

    law: int  # ControlLaw
    period: float  # control period T (s)
    transmission_ratio: float  # 2 pi / l: F_a = ratio * tau (rad/m)
    torque_limit: np.ndarray  # (3,) N*m, inf for none
    fk_tolerance: float  # Newton tolerance of the forward kinematics (m)
    geometry: Geometry
    theta_nominal: np.ndarray  # (6,)
    pd: PDGains
    sync: SyncGains
    estimator: EstimatorParams


class EstimatorState(NamedTuple):
    """What the estimator keeps between samples (filters act on (3, 6) regressors)."""

    theta_hat: np.ndarray  # (6,)
    gain: np.ndarray  # (6, 6) P
    norm_vector: np.ndarray  # (6,) power-iteration vector for ||P||
    filtered_momentum: np.ndarray  # F[Y_H]
    filtered_transpose: np.ndarray  # F[Y_T]
    filtered_friction: np.ndarray  # F[Y_v]
    previous_momentum: np.ndarray  # Y_H at the previous sample (trapezoidal filter input)
    previous_transpose: np.ndarray  # Y_T at the previous sample
    previous_friction: np.ndarray  # Y_v at the previous sample
    filtered_force: np.ndarray  # (3,) F[F_a]
    # Work arrays each update refills (so that it allocates none): this sample's (3, n)
    # regressors Y_H, Y_T, Y_v and W, and the (n, 3) and (n, n) products of the gain update.
    momentum: np.ndarray
    transpose: np.ndarray
    friction: np.ndarray
    prediction: np.ndarray
    gain_regressor: np.ndarray  # P W^T (n, 3)
    correction: np.ndarray  # (n, n)


class ControllerState(NamedTuple):
    """What a controller keeps between samples; every run starts from a fresh one."""

    samples: np.ndarray  # (1,) int64: samples computed so far
    pose_estimate: np.ndarray  # its own forward-kinematics pose (warm start)
    applied_force: np.ndarray  # F_a commanded at the last sample (N)
    sync_integral: np.ndarray  # AS_LYAPUNOV: sigma, the integral of eps
    previous_q_dot: np.ndarray  # FILTERED_DIFFERENCE: the last measured q_dot
    acceleration_estimate: np.ndarray  # FILTERED_DIFFERENCE: filtered q_ddot estimate
    estimator: EstimatorState
    # Work arrays each step refills (kept here so that a step allocates none of them): the
    # terms at the reference (X_d, X_d_dot) and at the measured (X_hat, X_hat_dot).
    desired_terms: StateTerms
    measured_terms: StateTerms
    regressor: np.ndarray  # (3, n) this sample's Y(q, q_dot, u, u_dot)


class ReferenceSample(NamedTuple):
    """The desired platform motion at one sample."""

    pose: np.ndarray  # X_d (m, m, rad)
    rate: np.ndarray  # X_d_dot
    accel: np.ndarray  # X_d_ddot


class JointMotion(NamedTuple):
    """The joint-space motion one sample's control law works on (each (3,) unless noted)."""

    q_dot: np.ndarray  # measured q_dot (m/s)
    q_d_dot: np.ndarray  # desired q_dot
    q_d_ddot: np.ndarray  # desired q_ddot (m/s^2)
    tracking: np.ndarray  # e = q - q_d (m)
    tracking_rate: np.ndarray  # e_dot
    synchronization: np.ndarray  # eps (eq. 8)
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
