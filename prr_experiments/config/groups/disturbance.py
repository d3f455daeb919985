"""The ``disturbance`` group: an external force on the true plant, held over each control
period, its kind the option's schema."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING, DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.effects import DisturbanceSettings


@dataclass
class DisturbanceConfig:
    """Base of every disturbance option: an external force, held over each control period."""

    name: str = MISSING


@dataclass
class NoDisturbanceConfig(DisturbanceConfig):
    name: str = "none"


@dataclass
class ForceDisturbanceConfig(DisturbanceConfig):
    """What every disturbance has: where, on which legs (or wrench axes), how big, when."""

    # sliders (N along each guide) | platform (wrench)
    target: str = setting(DisturbanceSettings, "target")
    # scale per leg (platform: F_x, F_y, M_z)
    legs: list[float] = setting(DisturbanceSettings, "legs", default=[1.0, 0.0, 0.0])
    # N (N*m for M_z); white noise: the standard deviation
    magnitude: float = setting(DisturbanceSettings, "magnitude", default=20.0)
    start_time: float = setting(DisturbanceSettings, "start_time", default=0.01)  # s


@dataclass
class StepDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "step"
    # s; null: to the end of the run
    duration: float | None = setting(DisturbanceSettings, "duration")


@dataclass
class ImpulseDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "impulse"
    duration: float = setting(DisturbanceSettings, "duration", default=0.001)  # s


@dataclass
class PeriodicDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "periodic"
    frequency: float = setting(DisturbanceSettings, "frequency")  # Hz
    phase: float = setting(DisturbanceSettings, "phase")  # rad


@dataclass
class WhiteNoiseDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "white_noise"
    # Hz, first-order low-pass corner
    bandwidth: float = setting(DisturbanceSettings, "bandwidth")
    seed: int = setting(DisturbanceSettings, "seed")


GROUP = Group(
    "disturbance",
    "a disturbance",
    {
        "none": Option(NoDisturbanceConfig, calls(DisturbanceSettings, kind="none")),
        "step": Option(StepDisturbanceConfig, calls(DisturbanceSettings, kind="step")),
        "impulse": Option(ImpulseDisturbanceConfig, calls(DisturbanceSettings, kind="impulse")),
        "periodic": Option(PeriodicDisturbanceConfig, calls(DisturbanceSettings, kind="periodic")),
        "white_noise": Option(
            WhiteNoiseDisturbanceConfig, calls(DisturbanceSettings, kind="white_noise")
        ),
    },
)


def build_disturbance(cfg: DictConfig) -> DisturbanceSettings:
    """The disturbance of the ``disturbance`` group (its kind is its schema)."""
    return build(GROUP, cfg)
