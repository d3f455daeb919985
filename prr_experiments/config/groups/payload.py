"""The ``payload`` group: a payload at the platform's centroid, in the true plant only."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.settings import PayloadSettings


@dataclass
class PayloadConfig:
    """A payload at the platform's centroid, in the true plant only."""

    name: str = "none"
    mass: float = setting(PayloadSettings, "mass")  # kg
    inertia: float = setting(PayloadSettings, "inertia")  # kg m^2 about the centroid
    step_time: float | None = setting(PayloadSettings, "step_time")  # s; null: from the start


GROUP = Group("payload", "a payload", {"payload": Option(PayloadConfig, calls(PayloadSettings))})


def build_payload(cfg: DictConfig) -> PayloadSettings:
    """The true plant's payload from the ``payload`` group."""
    return build(GROUP, cfg)
