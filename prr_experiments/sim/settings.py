"""Settings of a simulation run (SPEC 6): timing, integrator, sensors, actuators, payload."""

from __future__ import annotations

import math
from dataclasses import dataclass

INTEGRATORS = ("rk4", "scipy")
PLANTS = ("model", "mujoco")
VELOCITY_SOURCES = ("exact", "difference", "filtered_difference")
#: The most threads ``sim.threads`` may ask for.
MAX_THREADS = 256
#: Default largest RK4 step of the smooth plant (s); see :mod:`prr_experiments.sim.stepping`.
MAX_STEP = 1e-4


def _check(name: str, value: float, low: float, high: float, inclusive_low: bool = False) -> None:
    ok = math.isfinite(value) and (value >= low if inclusive_low else value > low) and value <= high
    if not ok:
        bracket = "[" if inclusive_low else "("
        raise ValueError(
            f"{name} = {value!r} is not allowed: allowed range {bracket}{low:g}, {high:g}]"
        )


@dataclass(frozen=True)
class SensorSettings:
    """Measurement model. Defaults: ideal sensors (exact ``q`` and ``q_dot``).

    Parameters
    ----------
    position_noise : float
        Standard deviation of white noise on each slider position (m).
    velocity_noise : float
        Standard deviation of white noise on each slider velocity (m/s), ``velocity="exact"`` only.
    encoder_counts : int
        Motor encoder counts per revolution, 0 for none; quantizes ``q`` to ``lead / counts``.
    velocity : {"exact", "difference", "filtered_difference"}
        ``exact``: the true ``q_dot`` (plus noise); ``difference``: backward difference of the
        measured positions over one control period (zero at the first sample, which is at
        rest); ``filtered_difference``: that difference through a first-order low-pass of rate
        ``velocity_filter_rate``.
    seed : int
        Seed of the noise generator (same seed, same run).
    velocity_filter_rate : float
        Corner of the velocity low-pass (rad/s), ``filtered_difference`` only.
    """

    position_noise: float = 0.0
    velocity_noise: float = 0.0
    encoder_counts: int = 0
    velocity: str = "exact"
    seed: int = 0
    velocity_filter_rate: float = 2000.0

    def __post_init__(self) -> None:
        _check("sim.sensor.position_noise", self.position_noise, 0.0, 1e-2, inclusive_low=True)
        _check("sim.sensor.velocity_noise", self.velocity_noise, 0.0, 10.0, inclusive_low=True)
        if int(self.encoder_counts) != self.encoder_counts or self.encoder_counts < 0:
            raise ValueError(
                f"sim.sensor.encoder_counts = {self.encoder_counts!r} is not allowed: "
                "an integer >= 0"
            )
        if self.velocity not in VELOCITY_SOURCES:
            raise ValueError(
                f"sim.sensor.velocity = {self.velocity!r} is not allowed; "
                f"allowed: {list(VELOCITY_SOURCES)}"
            )
        _check("sim.sensor.velocity_filter_rate", self.velocity_filter_rate, 0.0, 1e7)


@dataclass(frozen=True)
class PayloadSettings:
    """A payload at the platform's centroid, in the true plant only (the controllers start
    from the nominal parameters: that is the parametric uncertainty).

    ``step_time`` None: present from the start; otherwise added at that time (s).
    """

    mass: float = 0.0
    inertia: float = 0.0
    step_time: float | None = None

    def __post_init__(self) -> None:
        _check("payload.mass", self.mass, 0.0, 100.0, inclusive_low=True)
        _check("payload.inertia", self.inertia, 0.0, 10.0, inclusive_low=True)
        if self.step_time is not None:
            _check("payload.step_time", self.step_time, 0.0, 1e4, inclusive_low=True)


@dataclass(frozen=True)
class SimSettings:
    """Sampled-data closed loop (SPEC 6).

    Parameters
    ----------
    control_rate : float
        Controller sampling rate (Hz); torques are held between samples.
    max_step : float
        Largest fixed RK4 step (s) of the smooth plant; the steps per control period are
        derived from it and from the friction law (:mod:`prr_experiments.sim.stepping`).
    substeps : int, optional
        Fixed RK4 steps per control period, overriding the derived number.
    integrator : {"rk4", "scipy"}
        ``rk4``: the compiled fixed-step loop; ``scipy``: an adaptive ``solve_ivp`` (DOP853)
        across each period, as a reference (slow).
    initial_offset : tuple of 3 floats
        The plant starts at rest at the reference's first pose plus this offset (m, m, rad),
        for initial-error transients; the controller's FK still starts at the reference.
    plant : {"model", "mujoco"}
        ``model``: our reduced model; ``mujoco``: the same mechanism built in MuJoCo, one RK4
        step per control period (``substeps`` and ``integrator`` do not apply).
    settle_time : float
        Simulated time after the trajectory's end (s).
    duration : float, optional
        Total simulated time (s); overrides ``trajectory end + settle_time``.
    torque_limit : float, optional
        Motor torque saturation (N*m), None for none.
    replicates : int
        How many runs of the same setup with seeds ``s .. s + N - 1`` for every random effect
        (sensor noise, disturbance noise, torque noise, random model errors).
    threads : int
        Threads that run a run's replicates at once (``numba.prange``; at most numba's
        ``NUMBA_NUM_THREADS``); 1 runs them one after another. Keep 1 under a launcher that
        already runs one job per core (joblib, SLURM arrays): threads would compete with it.
    """

    control_rate: float = 10_000.0
    max_step: float = MAX_STEP
    substeps: int | None = None
    integrator: str = "rk4"
    settle_time: float = 0.010
    duration: float | None = None
    torque_limit: float | None = None
    rtol: float = 1e-10
    atol: float = 1e-12
    divergence_speed: float = 100.0
    plant: str = "model"
    initial_offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    sensor: SensorSettings = SensorSettings()
    replicates: int = 1
    threads: int = 1

    def __post_init__(self) -> None:
        if int(self.threads) != self.threads or not 1 <= self.threads <= MAX_THREADS:
            raise ValueError(
                f"sim.threads = {self.threads!r} is not allowed: an integer in [1, {MAX_THREADS}]"
            )
        if int(self.replicates) != self.replicates or not 1 <= self.replicates <= 10_000:
            raise ValueError(
                f"sim.replicates = {self.replicates!r} is not allowed: an integer in [1, 10000]"
            )
        _check("sim.control_rate", self.control_rate, 10.0, 1e6)
        if self.substeps is not None and (
            int(self.substeps) != self.substeps or not 1 <= self.substeps <= 1000
        ):
            raise ValueError(
                f"sim.substeps = {self.substeps!r} is not allowed: an integer in [1, 1000] or "
                "null (derived from sim.max_step)"
            )
        _check("sim.max_step", self.max_step, 1e-8, 1e-2)
        if self.integrator not in INTEGRATORS:
            raise ValueError(
                f"sim.integrator = {self.integrator!r} is not allowed; allowed: {list(INTEGRATORS)}"
            )
        _check("sim.settle_time", self.settle_time, 0.0, 1e4, inclusive_low=True)
        if self.duration is not None:
            _check("sim.duration", self.duration, 0.0, 1e4)
        if self.torque_limit is not None:
            _check("sim.torque_limit", self.torque_limit, 0.0, 1e4)
        _check("sim.divergence_speed", self.divergence_speed, 0.0, 1e6)
        if len(self.initial_offset) != 3 or not all(
            math.isfinite(v) and abs(v) <= 0.05 for v in self.initial_offset
        ):
            raise ValueError(
                f"sim.initial_offset = {list(self.initial_offset)} is not allowed: three finite "
                "values within +-0.05 (m, m, rad)"
            )
        if self.plant not in PLANTS:
            raise ValueError(f"sim.plant = {self.plant!r} is not allowed; allowed: {list(PLANTS)}")

    @property
    def control_period(self) -> float:
        return 1.0 / self.control_rate

    def run_duration(self, trajectory) -> float:
        """Simulated time (s): ``duration`` if set, else the trajectory's end + ``settle_time``."""
        if self.duration is not None:
            return self.duration
        return trajectory.duration + self.settle_time
