"""The ``robot`` group: geometry (SPEC 3.1) and parameters (paper Table 1; SPEC 3.3
assumptions) of the plant's nominal model."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from omegaconf import DictConfig

from prr_experiments.allowed import Number, Numbers
from prr_experiments.config.checks import ConfigError, shown
from prr_experiments.config.keys import defaults_of, key
from prr_experiments.config.registry import Group, Option, build
from prr_experiments.config.values import Checked
from prr_experiments.robot import PRRRobot, RobotGeometry, RobotParameters

_PARAMETERS = defaults_of(RobotParameters)
_GEOMETRY = defaults_of(RobotGeometry.default)
_ROBOT = defaults_of(PRRRobot)
_LENGTH = Number(0.0, 10.0, low_open=True, unit="m")
_MASS = Number(0.0, 1e3, low_open=True, unit="kg")
_INERTIA = Number(0.0, 1e3, low_open=True, unit="kg m^2")
_THRESHOLD = Number(0.0, 1.0, high_open=True)
_EXPLICIT = ("guide_points", "guide_directions", "platform_joints")


@dataclass
class RobotConfig:
    """Geometry (SPEC 3.1) and parameters (paper Table 1; SPEC 3.3 assumptions)."""

    name: str = "prr_default"
    side: float = key(_GEOMETRY["side"], _LENGTH)  # platform side a
    link_length: float = key(_GEOMETRY["link_length"], _LENGTH)  # L
    # Preset layout: the guides' distance and directions t_i.
    guide_distance: float = key(_GEOMETRY["guide_distance"], Number(0.0, 10.0, unit="m"))
    guide_angles: list[float] = key(
        [math.radians(angle) for angle in _GEOMETRY["guide_angles_deg"]],
        Numbers((3,), "angles (rad)"),
    )
    # Explicit layout (each 3 rows of 2 values, m); null keeps the preset's.
    guide_points: list[Any] | None = key(None, Numbers((3, 2), "numbers (m)"))
    guide_directions: list[Any] | None = key(None, Numbers((3, 2)))
    platform_joints: list[Any] | None = key(None, Numbers((3, 2), "numbers (m)"))
    branches: list[float] = key([1.0, 1.0, 1.0], Numbers((3,), "numbers, each +1 or -1"))
    # [[min, max]] * 3; null for none.
    stroke_limits: list[Any] | None = key(None, Numbers((3, 2), "numbers [min, max] (m)"))
    platform_mass: float = key(_PARAMETERS["platform_mass"], _MASS)
    # null: m_P a^2 / 12 (uniform plate, assumption)
    platform_inertia: float | None = key(None, _INERTIA)
    link_mass: float = key(_PARAMETERS["link_mass"], _MASS)
    link_inertia: float | None = key(None, _INERTIA)  # null: m L^2 / 12 (slender rod)
    slider_mass: float = key(_PARAMETERS["slider_mass"], _MASS)
    motor_inertia: float = key(_PARAMETERS["motor_inertia"], Number(0.0, 1.0, unit="kg m^2"))
    screw_lead: float = key(_PARAMETERS["screw_lead"], Number(0.0, 1.0, low_open=True, unit="m"))
    viscous_friction: float = key(_PARAMETERS["viscous_friction"], Number(0.0, 1e6, unit="kg/s"))
    guide_singularity_threshold: float = key(_ROBOT["guide_singularity_threshold"], _THRESHOLD)
    platform_singularity_threshold: float = key(
        _ROBOT["platform_singularity_threshold"], _THRESHOLD
    )


def _identical_legs(geometry: RobotGeometry) -> tuple[int, int] | None:
    """A pair of legs with the same guide line, platform joint and assembly (then the direct
    matrix has two equal rows at every pose: a type ii singularity everywhere)."""
    points, directions = geometry.guide_points, geometry.guide_directions
    joints, branches = geometry.platform_joints, geometry.branches
    scale = geometry.link_length
    for i in range(3):
        for j in range(i + 1, 3):
            alignment = float(directions[i] @ directions[j])
            offset = points[j] - points[i]
            same_line = (
                abs(abs(alignment) - 1.0) < 1e-12
                and abs(offset[0] * directions[i][1] - offset[1] * directions[i][0]) < 1e-12 * scale
            )
            same_joint = np.linalg.norm(joints[j] - joints[i]) < 1e-12 * scale
            # Opposite guide directions with opposite branches give the same slider.
            same_branch = branches[j] == branches[i] * np.sign(alignment)
            if same_line and same_joint and same_branch:
                return i, j
    return None


def _geometry_keys(values: Checked) -> str:
    """The keys that set the layout: the explicit ones given, else the preset's."""
    explicit = [name for name in _EXPLICIT if values[name] is not None]
    preset = [] if len(explicit) == 3 else ["guide_angles", "guide_distance", "side"]
    return ", ".join(f"robot.{name}" for name in [*explicit, *preset, "branches"])


def _check_layout(geometry: RobotGeometry, values: Checked) -> None:
    """Refuse a layout that is singular at every pose (before any trajectory is tried)."""
    if geometry.platform_radius < 1e-9 * geometry.link_length:
        raise ConfigError(
            f"{_geometry_keys(values)}: the platform joints all sit at the platform's mass "
            "centre, so no slider motion can rotate the platform (singular at every pose); "
            "allowed: platform joints spread around the mass centre"
        )
    twins = _identical_legs(geometry)
    if twins is not None:
        i, j = twins
        typed = "; ".join(
            f"robot.{name} = {shown(values.typed[name])}"
            for name in ("guide_angles", *_EXPLICIT)
            if name == "guide_angles" or values[name] is not None
        )
        raise ConfigError(
            f"{_geometry_keys(values)} are not allowed: legs {i + 1} and {j + 1} are identical "
            "(the same guide line, platform joint and assembly branch), so the platform is at "
            f"a type ii singularity at every pose ({typed}); allowed: three distinct legs"
        )


def _geometry(values: Checked) -> RobotGeometry:
    preset = RobotGeometry.default(
        side=values["side"],
        link_length=values["link_length"],
        guide_distance=values["guide_distance"],
        guide_angles_deg=tuple(np.rad2deg(values["guide_angles"])),
    )
    explicit = {
        name: getattr(preset, name) if values[name] is None else values[name] for name in _EXPLICIT
    }
    strokes = values["stroke_limits"]
    return RobotGeometry(
        **explicit,
        link_length=values["link_length"],
        branches=values["branches"],
        stroke_limits=np.tile([-np.inf, np.inf], (3, 1)) if strokes is None else strokes,
    )


def _parameters(values: Checked) -> RobotParameters:
    platform_inertia, link_inertia = values["platform_inertia"], values["link_inertia"]
    return RobotParameters(
        platform_mass=values["platform_mass"],
        platform_inertia=values["platform_mass"] * values["side"] ** 2 / 12.0
        if platform_inertia is None
        else platform_inertia,
        link_mass=values["link_mass"],
        link_inertia=values["link_mass"] * values["link_length"] ** 2 / 12.0
        if link_inertia is None
        else link_inertia,
        slider_mass=values["slider_mass"],
        motor_inertia=values["motor_inertia"],
        screw_lead=values["screw_lead"],
        viscous_friction=values["viscous_friction"],
    )


def _robot(values: Checked) -> PRRRobot:
    # Derived values only after their inputs passed their checks.
    geometry, parameters = _geometry(values), _parameters(values)
    _check_layout(geometry, values)
    return PRRRobot(
        geometry,
        parameters,
        values["guide_singularity_threshold"],
        values["platform_singularity_threshold"],
    )


GROUP = Group("robot", "a robot", {"prr_default": Option(RobotConfig, _robot)})


def build_robot(cfg: DictConfig) -> PRRRobot:
    """The plant's nominal model from the ``robot`` group."""
    return build(GROUP, cfg)
