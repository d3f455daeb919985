"""Named records of the compiled closed loop: what the plant needs, what the sensors do, what
a run logs, and how it ended.

``NamedTuple``s of arrays (numba compiles and caches them like structs). Time series are
time-major, ``(n_samples, 3)`` for 3-vectors, SI units. The plant's integration state is
``(X, X_dot, z)``, shape (9,): the pose, its rate and the LuGre bristle deflection of each leg
(zero and unused by the other friction laws).
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np

from prr_experiments.control.records import ControlSignals
from prr_experiments.robot.records import GeometryRecord


class RunStatus(IntEnum):
    """How a run ended (``COMPLETED`` or the failure that stopped it)."""

    COMPLETED = 0
    DIVERGED = 1
    LEFT_WORKSPACE = 2
    SINGULAR = 3
    FK_FAILED = 4
    CONTROLLER_FAILED = 5


class PlantDetail(IntEnum):
    """What exactly was wrong with the plant's state when a run stopped."""

    NONE = 0
    NOT_FINITE = 1
    TOO_FAST = 2
    UNREACHABLE = 3
    STROKE = 4
    GUIDE = 5
    PLATFORM = 6


class FrictionLaw(IntEnum):
    """The friction at each slider of the true plant (SPEC 13, docs/model.md)."""

    VISCOUS = 0  # f_v v (friction=none: Table 1's viscous friction)
    COULOMB = 1  # F_c tanh(v / v_c) + f_v v
    STRIBECK = 2  # Simscape's translational friction
    LUGRE = 3  # one bristle state per leg


class VelocitySource(IntEnum):
    """Where the measured slider velocity comes from."""

    EXACT = 0  # the true q_dot (plus noise)
    DIFFERENCE = 1  # backward difference of the measured q
    FILTERED_DIFFERENCE = 2  # that difference through a first-order low-pass


class FrictionModel(NamedTuple):
    """Friction at each slider (per leg, each (3,), SI units)."""

    law: int  # FrictionLaw
    viscous: np.ndarray  # f_v (N s/m); LuGre's sigma_2
    coulomb: np.ndarray  # F_c (N)
    static: np.ndarray  # F_s (N), Stribeck and LuGre
    stribeck_velocity: np.ndarray  # Stribeck: v_brk; LuGre: v_s (m/s)
    coulomb_velocity: np.ndarray  # v_c of the smooth sign tanh(v / v_c) (m/s)
    bristle_stiffness: np.ndarray  # LuGre sigma_0 (N/m)
    bristle_damping: np.ndarray  # LuGre sigma_1 (N s/m)


class Disturbance(NamedTuple):
    """External forces, sampled at the control rate and held over each period (row k: the
    period that starts at sample k)."""

    slider_force: np.ndarray  # (n, 3) N on the sliders, along their guides
    platform_wrench: np.ndarray  # (n, 3) (N, N, N*m) on the platform, fixed frame


class ActuatorModel(NamedTuple):
    """Between the controller's torque command and the slider force the plant receives."""

    lag_rate: float  # 1 / T_a (1/s) of the first-order torque response; 0: no lag
    delay_samples: int  # whole control periods between command and motor
    gain: np.ndarray  # (3,) 1 + torque-constant error of each motor
    torque_noise: np.ndarray  # (n, 3) N*m added to each held command
    transmission_ratio: float  # 2 pi / l: slider force = ratio * torque (rad/m)


class HealthLimits(NamedTuple):
    """Thresholds of the run-status checks on the plant's state."""

    guide_threshold: float  # smallest |d_i . u_i| / L (type i singularity)
    platform_threshold: float  # smallest platform conditioning (type ii singularity)
    divergence_speed: float  # m/s; faster (or rad/s times the platform radius) is "diverged"


class PayloadSchedule(NamedTuple):
    """The plant's true parameters over a run: ``theta_before`` for the periods that start
    before sample ``step_index``, ``theta_after`` from then on (a payload step at a sample
    instant; without a step both are the loaded parameters and ``step_index`` is 0)."""

    theta_before: np.ndarray  # (6,)
    theta_after: np.ndarray  # (6,)
    step_index: int


class PlantModel(NamedTuple):
    """What the compiled plant needs: its geometry, true parameters, friction, external
    forces, actuators and the health limits of the run statuses."""

    geometry: GeometryRecord
    payload: PayloadSchedule
    friction: FrictionModel
    disturbance: Disturbance
    actuator: ActuatorModel
    limits: HealthLimits


class SensorModel(NamedTuple):
    """Measurement model: noise (drawn before the run, seeded), quantization, velocity source."""

    resolution: float  # position quantum (m), 0 for none
    velocity_source: int  # VelocitySource
    velocity_filter_rate: float  # rad/s of the low-pass, FILTERED_DIFFERENCE only
    position_noise: np.ndarray  # (n, 3) m, added to the true q
    velocity_noise: np.ndarray  # (n, 3) m/s, added to the true q_dot (exact velocity only)


class References(NamedTuple):
    """The desired platform motion at every control sample, each (n, 3)."""

    pose: np.ndarray  # X_d (m, m, rad)
    rate: np.ndarray  # X_d_dot
    accel: np.ndarray  # X_d_ddot


class RunLog(NamedTuple):
    """Everything a run records at each control sample (row k: sample k), SI units."""

    pose: np.ndarray  # (n, 3) true X
    pose_rate: np.ndarray  # (n, 3) true X_dot
    q: np.ndarray  # (n, 3) true slider positions
    q_dot: np.ndarray  # (n, 3) true slider velocities
    applied_force: np.ndarray  # (n, 3) slider force from the motors at the sample (N)
    friction_force: np.ndarray  # (n, 3) friction force on each slider at the sample (N)
    q_measured: np.ndarray  # (n, 3)
    q_dot_measured: np.ndarray  # (n, 3)
    theta_hat: np.ndarray  # (n, p) the controller's estimate after the sample (p = 6 or 12)
    gain_diagonal: np.ndarray  # (n, p) diagonal of its P after the sample
    signals: ControlSignals  # each (n, 3)


class PlantWork(NamedTuple):
    """Work arrays of the plant's right-hand side and of one RK4 period (made once per run,
    so the integrator allocates nothing per stage)."""

    jacobian: np.ndarray  # (3, 3) J_P at the stage
    mass: np.ndarray  # (3, 3) M(X)
    mass_inverse: np.ndarray  # (3, 3)
    bias: np.ndarray  # (3,) N(X, X_dot) X_dot
    rhs: np.ndarray  # (3,) J_P^T F_net + w - n
    stages: np.ndarray  # (5, 9) k1..k4 and the stage state of RK4


class LoopOutcome(NamedTuple):
    """How the loop ended: ``samples`` rows of the log are complete."""

    status: int  # RunStatus
    samples: int
    plant_detail: int  # PlantDetail, for plant failures
    control_status: int  # ControlStatus, for controller failures
    leg: int  # the leg concerned (0-based), -1 for none


def new_run_log(n: int, parameters: int = 6) -> RunLog:
    """A zeroed log of ``n`` samples for a controller with ``parameters`` entries of theta."""
    signals = ControlSignals(*(np.zeros((n, 3)) for _ in ControlSignals._fields))
    return RunLog(
        pose=np.zeros((n, 3)),
        pose_rate=np.zeros((n, 3)),
        q=np.zeros((n, 3)),
        q_dot=np.zeros((n, 3)),
        applied_force=np.zeros((n, 3)),
        friction_force=np.zeros((n, 3)),
        q_measured=np.zeros((n, 3)),
        q_dot_measured=np.zeros((n, 3)),
        theta_hat=np.zeros((n, parameters)),
        gain_diagonal=np.zeros((n, parameters)),
        signals=signals,
    )
