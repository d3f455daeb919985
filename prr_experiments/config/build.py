"""The builders :func:`prr_experiments.experiment.build_experiment` calls, one per group
(each in its module of :mod:`prr_experiments.config.groups`), and the up-front check.

Each builder checks its group's keys as the user typed them, inputs before anything derived
from them, and raises :class:`~prr_experiments.config.checks.ConfigError` naming the full key,
the value and what is allowed; the CLI turns it into a clean message and exit status 2.
"""

from __future__ import annotations

from omegaconf import DictConfig

from prr_experiments.config.checks import ConfigError
from prr_experiments.config.groups.actuator import build_actuator
from prr_experiments.config.groups.controller import ControllerInputs, build_controller
from prr_experiments.config.groups.disturbance import build_disturbance
from prr_experiments.config.groups.estimator import build_estimator
from prr_experiments.config.groups.friction import build_friction
from prr_experiments.config.groups.mismatch import build_mismatch
from prr_experiments.config.groups.payload import build_payload
from prr_experiments.config.groups.population import build_population
from prr_experiments.config.groups.robot import build_robot
from prr_experiments.config.groups.sim import build_sim
from prr_experiments.config.groups.trajectory import build_trajectory
from prr_experiments.config.precheck import check_config, check_group
from prr_experiments.sim.effects import PlantEffects

__all__ = [
    "ConfigError",
    "ControllerInputs",
    "build_actuator",
    "build_controller",
    "build_disturbance",
    "build_effects",
    "build_estimator",
    "build_friction",
    "build_mismatch",
    "build_payload",
    "build_population",
    "build_robot",
    "build_sim",
    "build_trajectory",
    "check_config",
    "check_group",
]


def build_effects(cfg: DictConfig) -> PlantEffects:
    """The true plant's real-world effects (``friction``, ``disturbance``, ``actuator``)."""
    return PlantEffects(
        friction=build_friction(cfg.friction),
        disturbance=build_disturbance(cfg.disturbance),
        actuator=build_actuator(cfg.actuator),
    )
