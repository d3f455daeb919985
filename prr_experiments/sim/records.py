"""Named records of the compiled closed loop: what the plant needs, what the sensors do, what
a run logs, and how it ended.

``NamedTuple``s of arrays (numba compiles and caches them like structs). Time series are
time-major, ``(n_samples, 3)`` for 3-vectors, SI units.
"""

from __future__ import annotations

from enum import IntEnum
from typing import NamedTuple

import numpy as np

from prr_experiments.control.records import ControlSignals
from prr_experiments.robot.records import Geometry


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
    """What the compiled plant needs: its geometry, true parameters and health limits."""

    geometry: Geometry
    payload: PayloadSchedule
    limits: HealthLimits


class SensorModel(NamedTuple):
    """Measurement model: noise (drawn before the run, seeded), quantization, velocity source."""

    resolution: float  # position quantum (m), 0 for none
    difference_velocity: bool  # q_dot by backward difference of the measured q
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
    q_measured: np.ndarray  # (n, 3)
    q_dot_measured: np.ndarray  # (n, 3)
    theta_hat: np.ndarray  # (n, 6) the controller's estimate after the sample
    gain_diagonal: np.ndarray  # (n, 6) diagonal of its P after the sample
    signals: ControlSignals  # each (n, 3)


class LoopOutcome(NamedTuple):
    """How the loop ended: ``samples`` rows of the log are complete."""

    status: int  # RunStatus
    samples: int
    plant_detail: int  # PlantDetail, for plant failures
    control_status: int  # ControlStatus, for controller failures
    leg: int  # the leg concerned (0-based), -1 for none


def new_run_log(n: int) -> RunLog:
    """A zeroed log of ``n`` samples."""
    signals = ControlSignals(*(np.zeros((n, 3)) for _ in ControlSignals._fields))
    return RunLog(
        pose=np.zeros((n, 3)),
        pose_rate=np.zeros((n, 3)),
        q=np.zeros((n, 3)),
        q_measured=np.zeros((n, 3)),
        q_dot_measured=np.zeros((n, 3)),
        theta_hat=np.zeros((n, 6)),
        gain_diagonal=np.zeros((n, 6)),
        signals=signals,
    )
