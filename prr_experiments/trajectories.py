"""Desired platform trajectories (SPEC 4), evaluated analytically and vectorised.

Every trajectory maps sample times ``t`` (s, shape (n,)) to ``(X_d, X_d_dot, X_d_ddot)``, each
shape (n, 3) in (m, m, rad) and their rates, and has a ``duration`` (the end of its motion;
it is held afterwards). ``speed`` scales time: ``speed = 0.5`` runs the same path twice as
slowly, with velocities halved and accelerations quartered.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from prr_experiments.robot.errors import KinematicsError

#: The paper's start and end poses (section IV) and move time.
PAPER_START = (0.0, 0.0, math.radians(10.0))
PAPER_END = (0.020, 0.010, math.radians(60.0))
PAPER_DURATION = 0.020


class TrajectoryError(ValueError):
    """A trajectory that leaves the workspace or nears a singularity; names time and pose."""


def _profile(tau: np.ndarray, kind: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Normalised rest-to-rest profile ``s(tau)`` on [0, 1] and its first two derivatives."""
    inside = (tau > 0.0) & (tau < 1.0)
    tau_c = np.clip(tau, 0.0, 1.0)
    if kind == "sinusoidal":
        # Paper eq. 25: s = tau - sin(2 pi tau) / (2 pi).
        s = tau_c - np.sin(2 * np.pi * tau_c) / (2 * np.pi)
        ds = 1.0 - np.cos(2 * np.pi * tau_c)
        dds = 2 * np.pi * np.sin(2 * np.pi * tau_c)
    elif kind == "quintic":
        s = tau_c**3 * (10.0 - 15.0 * tau_c + 6.0 * tau_c**2)
        ds = 30.0 * tau_c**2 * (1.0 - tau_c) ** 2
        dds = 60.0 * tau_c * (1.0 - tau_c) * (1.0 - 2.0 * tau_c)
    else:
        raise ValueError(f"profile = {kind!r} is not allowed; allowed: 'sinusoidal', 'quintic'")
    return s, np.where(inside, ds, 0.0), np.where(inside, dds, 0.0)


@dataclass(frozen=True)
class PointToPoint:
    """Rest-to-rest move from ``start`` to ``end`` in ``move_time`` seconds, then held.

    ``profile="sinusoidal"`` is the paper's eq. 25 shape; ``"quintic"`` the minimum-jerk one.
    """

    start: tuple[float, float, float] = PAPER_START
    end: tuple[float, float, float] = PAPER_END
    move_time: float = PAPER_DURATION
    profile: str = "sinusoidal"
    speed: float = 1.0

    def __post_init__(self) -> None:
        if not (self.move_time > 0 and math.isfinite(self.move_time)):
            raise ValueError(f"move_time = {self.move_time!r} is not allowed: it must be > 0")
        if not (self.speed > 0 and math.isfinite(self.speed)):
            raise ValueError(f"speed = {self.speed!r} is not allowed: it must be > 0")
        _profile(np.zeros(1), self.profile)

    @property
    def duration(self) -> float:
        return self.move_time / self.speed

    def evaluate(self, t) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        t = np.atleast_1d(np.asarray(t, dtype=float))
        start = np.asarray(self.start, dtype=float)
        delta = np.asarray(self.end, dtype=float) - start
        s, ds, dds = _profile(t / self.duration, self.profile)
        pose = start + s[:, None] * delta
        rate = (ds / self.duration)[:, None] * delta
        accel = (dds / self.duration**2)[:, None] * delta
        return pose, rate, accel


def paper(speed: float = 1.0) -> PointToPoint:
    """The paper's move, 50-degree reading: ``phi`` from 10 to 60 deg in 20 ms (SPEC 4)."""
    return PointToPoint(PAPER_START, PAPER_END, PAPER_DURATION, "sinusoidal", speed)


def paper_eq25_literal(speed: float = 1.0) -> PointToPoint:
    """Eq. 25 as printed: ``phi_f`` is added to ``phi_I``, so ``phi`` ends at 70 deg."""
    end = (
        PAPER_START[0] + PAPER_END[0],
        PAPER_START[1] + PAPER_END[1],
        PAPER_START[2] + PAPER_END[2],
    )
    return PointToPoint(PAPER_START, end, PAPER_DURATION, "sinusoidal", speed)


def _ramp_integral(tau):
    """Integral of the quintic profile: ``int_0^tau s``, 0.5 at ``tau = 1``."""
    return tau**4 * (2.5 - 3.0 * tau + tau**2)


def _trapezoidal_phase(t, angular_rate, ramp_time, cruise_time):
    """Phase whose rate ramps 0 -> ``angular_rate`` -> 0 by quintics over ``ramp_time`` each,
    with ``cruise_time`` at full rate between; held after the end."""
    total = 2.0 * ramp_time + cruise_time
    t = np.clip(t, 0.0, total)
    up = np.clip(t / ramp_time, 0.0, 1.0)
    down = np.clip((total - t) / ramp_time, 0.0, 1.0)
    end_phase = angular_rate * (ramp_time + cruise_time)
    s_up, ds_up, _ = _profile(up, "quintic")
    s_down, ds_down, _ = _profile(down, "quintic")
    rising, falling = t < ramp_time, t > ramp_time + cruise_time
    phase = np.where(
        rising,
        angular_rate * ramp_time * _ramp_integral(up),
        np.where(
            falling,
            end_phase - angular_rate * ramp_time * _ramp_integral(down),
            angular_rate * (t - 0.5 * ramp_time),
        ),
    )
    rate = angular_rate * np.where(rising, s_up, np.where(falling, s_down, 1.0))
    accel = np.where(
        rising,
        angular_rate * ds_up / ramp_time,
        np.where(falling, -angular_rate * ds_down / ramp_time, 0.0),
    )
    return phase, rate, accel


@dataclass(frozen=True)
class Circle:
    """The platform centre on a circle (``phi`` fixed), from rest to rest.

    Starts at ``centre + radius (1, 0)``; the angular rate ramps up over ``ramp_time``, runs
    ``revolutions`` turns at ``2 pi / period`` and ramps down over ``ramp_time`` (quintic
    ramps, so velocity and acceleration are continuous).
    """

    centre: tuple[float, float] = (0.0, 0.0)
    radius: float = 0.01
    period: float = 0.2
    orientation: float = math.radians(10.0)
    revolutions: float = 2.0
    ramp_time: float = 0.05
    speed: float = 1.0

    def __post_init__(self) -> None:
        for name in ("radius", "period", "revolutions", "ramp_time", "speed"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise ValueError(f"{name} = {value!r} is not allowed: it must be > 0")

    @property
    def duration(self) -> float:
        return (2.0 * self.ramp_time + self.revolutions * self.period) / self.speed

    def evaluate(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        omega = 2 * np.pi / self.period
        phase, rate, accel = _trapezoidal_phase(
            t * self.speed, omega, self.ramp_time, self.revolutions * self.period
        )
        rate = rate * self.speed
        accel = accel * self.speed**2
        cos_p, sin_p = np.cos(phase), np.sin(phase)
        n = t.size
        pose = np.empty((n, 3))
        vel = np.zeros((n, 3))
        acc = np.zeros((n, 3))
        pose[:, 0] = self.centre[0] + self.radius * cos_p
        pose[:, 1] = self.centre[1] + self.radius * sin_p
        pose[:, 2] = self.orientation
        vel[:, 0] = -self.radius * sin_p * rate
        vel[:, 1] = self.radius * cos_p * rate
        acc[:, 0] = -self.radius * (cos_p * rate**2 + sin_p * accel)
        acc[:, 1] = self.radius * (-sin_p * rate**2 + cos_p * accel)
        return pose, vel, acc


@dataclass(frozen=True)
class MultiSine:
    """A persistently exciting periodic motion about ``centre``, starting at rest.

    Axis j follows ``centre_j + sum_k A_jk (1 - cos(w_jk t))`` with distinct frequencies per
    axis and harmonic, so the regressor is excited in every direction (parameter convergence
    needs that). Frequencies are ``base_frequency`` times ``harmonics[j]``.
    """

    centre: tuple[float, float, float] = (0.0, 0.0, math.radians(10.0))
    amplitudes: tuple[tuple[float, ...], ...] = (
        (0.006, 0.003),
        (0.006, 0.003),
        (math.radians(12.0), math.radians(6.0)),
    )
    harmonics: tuple[tuple[float, ...], ...] = ((1.0, 3.0), (2.0, 5.0), (1.5, 4.0))
    base_frequency: float = 2.0
    duration_s: float = 10.0
    speed: float = 1.0

    def __post_init__(self) -> None:
        for name in ("base_frequency", "duration_s", "speed"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise ValueError(f"{name} = {value!r} is not allowed: it must be > 0")
        if len(self.amplitudes) != 3 or len(self.harmonics) != 3:
            raise ValueError("amplitudes and harmonics need one list per axis (x, y, phi)")
        for j in range(3):
            if len(self.amplitudes[j]) != len(self.harmonics[j]):
                raise ValueError(
                    f"amplitudes[{j}] and harmonics[{j}] have different lengths: "
                    f"{len(self.amplitudes[j])} vs {len(self.harmonics[j])}"
                )

    @property
    def duration(self) -> float:
        return self.duration_s / self.speed

    def evaluate(self, t):
        t = np.atleast_1d(np.asarray(t, dtype=float))
        n = t.size
        pose = np.tile(np.asarray(self.centre, dtype=float), (n, 1))
        vel = np.zeros((n, 3))
        acc = np.zeros((n, 3))
        for j in range(3):
            for amplitude, harmonic in zip(self.amplitudes[j], self.harmonics[j], strict=True):
                omega = 2 * np.pi * self.base_frequency * harmonic * self.speed
                pose[:, j] += amplitude * (1.0 - np.cos(omega * t))
                vel[:, j] += amplitude * omega * np.sin(omega * t)
                acc[:, j] += amplitude * omega**2 * np.cos(omega * t)
        return pose, vel, acc


def check_trajectory(robot, trajectory, dt: float = 1e-4, t_end: float | None = None) -> None:
    """Check every pose of ``trajectory`` sampled every ``dt`` up to ``t_end`` (default: its end).

    Raises
    ------
    TrajectoryError
        At the first sample that is unreachable, singular or out of stroke, naming time and
        pose and the underlying reason.
    """
    t_end = trajectory.duration if t_end is None else t_end
    times = np.append(np.arange(0.0, t_end, dt), t_end)
    poses, _, _ = trajectory.evaluate(times)
    for time, pose in zip(times, poses, strict=True):
        try:
            robot.check_pose(pose)
        except KinematicsError as error:
            raise TrajectoryError(
                f"trajectory leaves the usable workspace at t = {time:.6g} s: {error}"
            ) from error
