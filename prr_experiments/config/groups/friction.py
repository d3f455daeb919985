"""The ``friction`` group (SPEC 13): friction at each slider of the true plant, its law the
option's schema."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING, DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.effects import LUGRE_VISCOUS, FrictionSettings

#: The largest values typed per leg (N; m/s; N s/m; N/m): friction of a slider that its motor
#: can still move (the paper's sliders need tens of newtons), speeds and bristle parameters
#: orders of magnitude beyond the canonical LuGre ones (1e5 N/m, 316 N s/m, 0.4 N s/m).
_FORCE = 1e4
_SPEED = 10.0
_DAMPING = 1e5
_STIFFNESS = 1e9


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
    coulomb: list[float] = setting(FrictionSettings, "coulomb", high=_FORCE)  # F_c (N)
    # v_c (m/s)
    coulomb_velocity: list[float] = setting(FrictionSettings, "coulomb_velocity", high=_SPEED)
    # f_v (N s/m); null: robot.viscous_friction
    viscous: list[float] | None = setting(FrictionSettings, "viscous", high=_DAMPING)


@dataclass
class StribeckFrictionConfig(FrictionConfig):
    """Simscape's translational friction (Stribeck, Coulomb, viscous; per leg)."""

    name: str = "stribeck"
    coulomb: list[float] = setting(FrictionSettings, "coulomb", high=_FORCE)  # F_c (N)
    # F_s (N), the breakaway force
    static: list[float] = setting(FrictionSettings, "static", high=_FORCE)
    # v_brk (m/s)
    stribeck_velocity: list[float] = setting(FrictionSettings, "stribeck_velocity", high=_SPEED)
    # f_v (N s/m); null: robot.viscous_friction
    viscous: list[float] | None = setting(FrictionSettings, "viscous", high=_DAMPING)


@dataclass
class LuGreFrictionConfig(FrictionConfig):
    """LuGre (Canudas de Wit et al. 1995), one bristle state per leg."""

    name: str = "lugre"
    coulomb: list[float] = setting(FrictionSettings, "coulomb", high=_FORCE)  # F_c (N)
    static: list[float] = setting(FrictionSettings, "static", high=_FORCE)  # F_s (N)
    # v_s (m/s)
    stribeck_velocity: list[float] = setting(FrictionSettings, "stribeck_velocity", high=_SPEED)
    # N/m
    sigma_0: list[float] = setting(FrictionSettings, "bristle_stiffness", high=_STIFFNESS)
    sigma_1: list[float] = setting(FrictionSettings, "bristle_damping", high=_DAMPING)  # N s/m
    # N s/m, viscous (canonical value)
    sigma_2: list[float] = setting(
        FrictionSettings, "viscous", default=[LUGRE_VISCOUS] * 3, high=_DAMPING
    )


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
