"""The ``trajectory`` group (SPEC 4): the reference the platform follows."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from omegaconf import MISSING, DictConfig

from prr_experiments import trajectories as tr
from prr_experiments.allowed import Depends, Number, Numbers, OneOf
from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls

_POSE = Numbers((3,), "numbers (m, m, rad)")
_SECONDS = Number(0.0, 1e4, low_open=True, unit="s")


def _harmonics(values) -> Numbers:
    """One positive harmonic per amplitude (as many columns as ``amplitudes`` has)."""
    return Numbers(
        (3, len(values["amplitudes"][0])),
        "harmonics",
        each=Number(0.0, low_open=True),
        each_text="each > 0",
    )


@dataclass
class TrajectoryConfig:
    """Base of every trajectory option (SPEC 4)."""

    name: str = MISSING
    # Time scaling: 0.5 runs twice as slowly.
    speed: float = setting(tr.PointToPoint, "speed", spec=Number(0.0, 100.0, low_open=True))


@dataclass
class PaperTrajectoryConfig(TrajectoryConfig):
    """The paper's move, 50-degree reading of eq. 25."""

    name: str = "paper"


@dataclass
class PaperLiteralTrajectoryConfig(TrajectoryConfig):
    """Eq. 25 exactly as printed (phi ends at 70 deg)."""

    name: str = "paper_eq25_literal"


@dataclass
class PointToPointConfig(TrajectoryConfig):
    """Rest-to-rest move between two poses (x, y in m, phi in rad)."""

    name: str = "point_to_point"
    start: list[float] = setting(tr.PointToPoint, "start", spec=_POSE)
    end: list[float] = setting(tr.PointToPoint, "end", spec=_POSE)
    move_time: float = setting(tr.PointToPoint, "move_time", spec=_SECONDS)
    # sinusoidal (eq. 25) | quintic
    profile: str = setting(tr.PointToPoint, "profile", spec=OneOf(("sinusoidal", "quintic")))


@dataclass
class CircleConfig(TrajectoryConfig):
    """The platform centre on a circle, phi fixed, quintic ramps in and out."""

    name: str = "circle"
    centre: list[float] = setting(tr.Circle, "centre", spec=Numbers((2,), "numbers (m)"))
    radius: float = setting(tr.Circle, "radius", spec=Number(0.0, 1.0, low_open=True, unit="m"))
    period: float = setting(tr.Circle, "period", spec=_SECONDS)  # per revolution at speed 1
    orientation: float = setting(tr.Circle, "orientation", spec=Number(unit="rad"))
    revolutions: float = setting(tr.Circle, "revolutions", spec=Number(0.0, 1e4, low_open=True))
    ramp_time: float = setting(tr.Circle, "ramp_time", spec=_SECONDS)


@dataclass
class MultiSineConfig(TrajectoryConfig):
    """A persistently exciting multi-sine about ``centre``."""

    name: str = "multisine"
    centre: list[float] = setting(tr.MultiSine, "centre", spec=_POSE)
    # One list per axis (m, m, rad), and the harmonic of each amplitude.
    amplitudes: list[Any] = setting(
        tr.MultiSine, "amplitudes", spec=Numbers((3, None), "amplitudes")
    )
    harmonics: list[Any] = setting(tr.MultiSine, "harmonics", spec=Depends(_harmonics))
    base_frequency: float = setting(
        tr.MultiSine, "base_frequency", spec=Number(0.0, 1e3, low_open=True, unit="Hz")
    )
    duration: float = setting(tr.MultiSine, "duration_s", spec=_SECONDS)


GROUP = Group(
    "trajectory",
    "a trajectory",
    {
        "paper": Option(PaperTrajectoryConfig, calls(tr.paper)),
        "paper_eq25_literal": Option(PaperLiteralTrajectoryConfig, calls(tr.paper_eq25_literal)),
        "point_to_point": Option(PointToPointConfig, calls(tr.PointToPoint)),
        "circle": Option(CircleConfig, calls(tr.Circle)),
        "multisine": Option(MultiSineConfig, calls(tr.MultiSine)),
    },
)


def build_trajectory(cfg: DictConfig):
    """The trajectory of the ``trajectory`` group (its kind is its schema)."""
    return build(GROUP, cfg)
