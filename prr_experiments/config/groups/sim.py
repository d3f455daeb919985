"""The ``sim`` group: the sampled-data closed loop (SPEC 6) and its sensors."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import DictConfig

from prr_experiments.config.keys import both, setting, when
from prr_experiments.config.registry import Group, Option, build
from prr_experiments.config.values import Checked
from prr_experiments.sim.settings import SensorSettings, SimSettings

_FIXED_STEP = both(when("integrator", "rk4"), when("plant", "model"))
_SCIPY = when("integrator", "scipy")


@dataclass
class SensorConfig:
    position_noise: float = setting(SensorSettings, "position_noise")  # m
    velocity_noise: float = setting(
        SensorSettings, "velocity_noise", applies=when("velocity", "exact")
    )  # m/s
    encoder_counts: int = setting(SensorSettings, "encoder_counts")  # per revolution; 0: none
    velocity: str = setting(SensorSettings, "velocity")  # exact | difference | filtered_difference
    seed: int = setting(SensorSettings, "seed")
    velocity_filter_rate: float = setting(
        SensorSettings, "velocity_filter_rate", applies=when("velocity", "filtered_difference")
    )  # rad/s


@dataclass
class SimConfig:
    """Sampled-data closed loop (SPEC 6)."""

    name: str = "default"
    control_rate: float = setting(SimSettings, "control_rate")  # Hz
    # Largest RK4 step (s), the substeps derived from it; or RK4 steps per period (null:
    # derived).
    max_step: float = setting(SimSettings, "max_step", applies=_FIXED_STEP)
    substeps: int | None = setting(SimSettings, "substeps", applies=_FIXED_STEP)
    # rk4 | scipy (adaptive reference, slow)
    integrator: str = setting(SimSettings, "integrator", applies=when("plant", "model"))
    settle_time: float = setting(SimSettings, "settle_time")  # s after the trajectory's end
    # s; overrides trajectory end + settle_time
    duration: float | None = setting(SimSettings, "duration")
    torque_limit: float | None = setting(SimSettings, "torque_limit")  # N*m
    divergence_speed: float = setting(SimSettings, "divergence_speed")  # m/s
    plant: str = setting(SimSettings, "plant")  # model (ours) | mujoco (optional extra)
    initial_offset: list[float] = setting(SimSettings, "initial_offset")  # m, m, rad
    # Runs with seeds s+r of every random effect, r = first_replicate .. first_replicate+N-1
    # (sim.first_replicate=17 sim.replicates=1 reruns replicate 17 alone), and the threads
    # running them at once (1 under joblib/SLURM).
    replicates: int = setting(SimSettings, "replicates")
    first_replicate: int = setting(SimSettings, "first_replicate")
    threads: int = setting(SimSettings, "threads")
    rtol: float = setting(SimSettings, "rtol", applies=_SCIPY)
    atol: float = setting(SimSettings, "atol", applies=_SCIPY)
    sensor: SensorConfig = field(default_factory=SensorConfig)


def _sim(values: Checked) -> SimSettings:
    sensor = SensorSettings(**values["sensor"].as_settings())
    return SimSettings(**values.as_settings(), sensor=sensor)


GROUP = Group("sim", "simulation settings", {"sim": Option(SimConfig, _sim)})


def build_sim(cfg: DictConfig) -> SimSettings:
    """The run's settings from the ``sim`` group."""
    return build(GROUP, cfg)
