"""The ``population`` group (SPEC 16): each replicate's plant a robot of its own, drawn from
documented distributions, or the config's robot for every replicate."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING, DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.population import PopulationSettings


@dataclass
class PopulationConfig:
    """Base of every population option."""

    name: str = MISSING


@dataclass
class NoPopulationConfig(PopulationConfig):
    """Every replicate is the robot of the config."""

    name: str = "none"


@dataclass
class RobotPopulationConfig(PopulationConfig):
    """Replicate ``r`` is the robot drawn with seed ``seed + r`` (the same for every
    controller); each spread is the half-width of a uniform distribution."""

    name: str = "robots"
    seed: int = setting(PopulationSettings, "seed")
    mass_spread: float = setting(PopulationSettings, "mass_spread")  # m_P, I_P, m, I, m_s: relative
    coulomb_max: float = setting(PopulationSettings, "coulomb_max")  # N, per leg, U(0, max) added
    coulomb_velocity: float = setting(PopulationSettings, "coulomb_velocity")  # m/s, v_c
    viscous_spread: float = setting(PopulationSettings, "viscous_spread")  # relative, per leg
    guide_angle_spread: float = setting(PopulationSettings, "guide_angle_spread")  # deg, per guide
    link_length_spread: float = setting(PopulationSettings, "link_length_spread")  # m, per link
    torque_constant_spread: float = setting(PopulationSettings, "torque_constant_spread")
    disturbance_start_spread: float = setting(PopulationSettings, "disturbance_start_spread")  # s
    disturbance_magnitude_spread: float = setting(
        PopulationSettings, "disturbance_magnitude_spread"
    )  # relative


GROUP = Group(
    "population",
    "a population of robots",
    {
        "none": Option(NoPopulationConfig, calls(PopulationSettings)),
        "robots": Option(RobotPopulationConfig, calls(PopulationSettings, robots=True)),
    },
)


def build_population(cfg: DictConfig) -> PopulationSettings:
    """The population of the ``population`` group."""
    return build(GROUP, cfg)
