"""The ``friction`` group (SPEC 13): friction at each slider of the true plant, its law the
option's schema."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING, DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.effects import LUGRE_VISCOUS, FrictionSettings


@dataclass
class FrictionConfig:
    """Base of every friction option (SPEC 13): friction at each slider of the true plant."""

    name: str = MISSING


@dataclass
class NoFrictionConfig(FrictionConfig):
    """The robot's own viscous friction (``robot.viscous_friction``, paper Table 1)."""

    name: str = "none"


@dataclass
class CoulombFrictionConfig(FrictionConfig):
    """Smooth Coulomb plus viscous: ``F_c tanh(v / v_c) + f_v v`` (per leg)."""

    name: str = "coulomb"
    coulomb: list[float] = setting(FrictionSettings, "coulomb")  # F_c (N)
    coulomb_velocity: list[float] = setting(FrictionSettings, "coulomb_velocity")  # v_c (m/s)
    # f_v (N s/m); null: robot.viscous_friction
    viscous: list[float] | None = setting(FrictionSettings, "viscous")


@dataclass
class StribeckFrictionConfig(FrictionConfig):
    """Simscape's translational friction (Stribeck, Coulomb, viscous; per leg)."""

    name: str = "stribeck"
    coulomb: list[float] = setting(FrictionSettings, "coulomb")  # F_c (N)
    static: list[float] = setting(FrictionSettings, "static")  # F_s (N), the breakaway force
    # v_brk (m/s)
    stribeck_velocity: list[float] = setting(FrictionSettings, "stribeck_velocity")
    # f_v (N s/m); null: robot.viscous_friction
    viscous: list[float] | None = setting(FrictionSettings, "viscous")


@dataclass
class LuGreFrictionConfig(FrictionConfig):
    """LuGre (Canudas de Wit et al. 1995), one bristle state per leg."""

    name: str = "lugre"
    coulomb: list[float] = setting(FrictionSettings, "coulomb")  # F_c (N)
    static: list[float] = setting(FrictionSettings, "static")  # F_s (N)
    stribeck_velocity: list[float] = setting(FrictionSettings, "stribeck_velocity")  # v_s (m/s)
    sigma_0: list[float] = setting(FrictionSettings, "bristle_stiffness")  # N/m
    sigma_1: list[float] = setting(FrictionSettings, "bristle_damping")  # N s/m
    # N s/m, viscous (canonical value)
    sigma_2: list[float] = setting(FrictionSettings, "viscous", default=[LUGRE_VISCOUS] * 3)


GROUP = Group(
    "friction",
    "a friction law",
    {
        "none": Option(NoFrictionConfig, calls(FrictionSettings, law="none")),
        "coulomb": Option(CoulombFrictionConfig, calls(FrictionSettings, law="coulomb")),
        "stribeck": Option(StribeckFrictionConfig, calls(FrictionSettings, law="stribeck")),
        "lugre": Option(LuGreFrictionConfig, calls(FrictionSettings, law="lugre")),
    },
)


def build_friction(cfg: DictConfig) -> FrictionSettings:
    """The friction of the ``friction`` group (its law is its schema)."""
    return build(GROUP, cfg)
