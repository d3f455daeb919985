"""The ``actuator`` group (SPEC 13): the motors between the torque command and the slider
force."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import DictConfig

from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.sim.effects import ActuatorSettings


@dataclass
class ActuatorConfig:
    """The motors between the torque command and the slider force (SPEC 13)."""

    name: str = "ideal"
    delay_samples: int = setting(ActuatorSettings, "delay_samples")  # whole control periods
    # g_i: motor i gives (1 + g_i) times the command
    torque_constant_error: list[float] = setting(ActuatorSettings, "torque_constant_error")
    torque_noise: float = setting(ActuatorSettings, "torque_noise")  # N*m, standard deviation
    seed: int = setting(ActuatorSettings, "seed")  # of the torque noise


@dataclass
class LagActuatorConfig(ActuatorConfig):
    """First-order torque response ``tau_dot = (tau_cmd - tau) / T_a``."""

    name: str = "lag"
    # T_a (s); zero is the ideal actuator, not a lag
    time_constant: float = setting(ActuatorSettings, "time_constant", default=0.0005, low_open=True)


GROUP = Group(
    "actuator",
    "an actuator model",
    {
        "ideal": Option(ActuatorConfig, calls(ActuatorSettings)),
        "lag": Option(LagActuatorConfig, calls(ActuatorSettings)),
    },
)


def build_actuator(cfg: DictConfig) -> ActuatorSettings:
    """The actuators of the ``actuator`` group."""
    return build(GROUP, cfg)
