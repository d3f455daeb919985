"""Settings of a simulation run (SPEC 6): timing, integrator, sensors, actuators, payload."""

from __future__ import annotations

from dataclasses import dataclass

from prr_experiments.allowed import SEED, Integer, Number, Numbers, OneOf, check_fields, limited

INTEGRATORS = ("rk4", "scipy")
PLANTS = ("model", "mujoco")
VELOCITY_SOURCES = ("exact", "difference", "filtered_difference")
#: The most threads ``sim.threads`` may ask for.
MAX_THREADS = 256
#: Default largest RK4 step of the smooth plant (s); see :mod:`prr_experiments.sim.stepping`.
MAX_STEP = 1e-4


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

    position_noise: float = limited(0.0, Number(0.0, 1e-2, unit="m"))
    velocity_noise: float = limited(0.0, Number(0.0, 10.0, unit="m/s"))
    encoder_counts: int = limited(0, Integer(0, 10**9, "per revolution"))
    velocity: str = limited("exact", OneOf(VELOCITY_SOURCES))
    seed: int = limited(0, SEED)
    velocity_filter_rate: float = limited(2000.0, Number(0.0, 1e7, low_open=True, unit="rad/s"))

    def __post_init__(self) -> None:
        check_fields(self, "sim.sensor")


@dataclass(frozen=True)
class PayloadSettings:
    """A payload at the platform's centroid, in the true plant only (the controllers start
    from the nominal parameters: that is the parametric uncertainty).

    ``step_time`` None: present from the start; otherwise added at that time (s).
    """

    mass: float = limited(0.0, Number(0.0, 100.0, unit="kg"))
    inertia: float = limited(0.0, Number(0.0, 10.0, unit="kg m^2"))
    step_time: float | None = limited(None, Number(0.0, 1e4, unit="s"))

    def __post_init__(self) -> None:
        check_fields(self, "payload")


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
        How many runs of the same setup with seeds ``s + r`` for every random effect (sensor
        noise, disturbance noise, torque noise, random model errors, a population's robots),
        ``r`` from ``first_replicate`` to ``first_replicate + replicates - 1``.
    first_replicate : int
        The first replicate's number: ``sim.first_replicate=17 sim.replicates=1`` reruns
        replicate 17 of a study alone, exactly.
    threads : int
        Threads that run a run's replicates at once (``numba.prange``; at most numba's
        ``NUMBA_NUM_THREADS``); 1 runs them one after another. Keep 1 under a launcher that
        already runs one job per core (joblib, SLURM arrays): threads would compete with it.
    """

    control_rate: float = limited(10_000.0, Number(10.0, 1e6, low_open=True, unit="Hz"))
    max_step: float = limited(MAX_STEP, Number(1e-8, 1e-2, low_open=True, unit="s"))
    substeps: int | None = limited(None, Integer(1, 1000))
    integrator: str = limited("rk4", OneOf(INTEGRATORS))
    settle_time: float = limited(0.010, Number(0.0, 1e4, unit="s"))
    duration: float | None = limited(None, Number(0.0, 1e4, low_open=True, unit="s"))
    torque_limit: float | None = limited(None, Number(0.0, 1e4, low_open=True, unit="N*m"))
    rtol: float = limited(1e-10, Number(1e-14, 1e-2))
    atol: float = limited(1e-12, Number(1e-16, 1e-2))
    divergence_speed: float = limited(100.0, Number(0.0, 1e6, low_open=True, unit="m/s"))
    plant: str = limited("model", OneOf(PLANTS))
    initial_offset: tuple[float, float, float] = limited(
        (0.0, 0.0, 0.0),
        Numbers(
            (3,),
            "numbers (m, m, rad)",
            each=Number(-0.05, 0.05),
            each_text="three finite values within +-0.05 (m, m, rad)",
        ),
    )
    sensor: SensorSettings = SensorSettings()
    replicates: int = limited(1, Integer(1, 10_000))
    first_replicate: int = limited(0, Integer(0, 10**6))
    threads: int = limited(1, Integer(1, MAX_THREADS))

    def __post_init__(self) -> None:
        check_fields(self, "sim")

    @property
    def control_period(self) -> float:
        return 1.0 / self.control_rate

    def run_duration(self, trajectory) -> float:
        """Simulated time (s): ``duration`` if set, else the trajectory's end + ``settle_time``."""
        if self.duration is not None:
            return self.duration
        return trajectory.duration + self.settle_time
