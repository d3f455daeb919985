"""The ``mismatch`` group (SPEC 13): how the controller's model differs from the plant, its
kind the option's schema."""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Any

from omegaconf import MISSING, DictConfig

from prr_experiments.config.keys import key, setting, when
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.config.values import Checked
from prr_experiments.control.model_error import FACTOR, ModelError
from prr_experiments.robot import PARAMETER_NAMES

#: A factor as typed: at most 100 (a drawn one may exceed it).
_TYPED_FACTOR = replace(FACTOR, high=100.0)
_RANDOM = when("random", True)
#: What a typed calibration error may be (rad; m): larger ones are not a calibration error but
#: another robot, whose model the controller cannot follow from t = 0 (fk_failed).
_ANGLE = 0.1
_LENGTH = 0.02


@dataclass
class MismatchConfig:
    """Base of every model-error option: the controller's model differs from the plant."""

    name: str = MISSING


@dataclass
class NoMismatchConfig(MismatchConfig):
    name: str = "none"


@dataclass
class ParameterMismatchConfig(MismatchConfig):
    """The controller's nominal parameters: the plant's times these factors."""

    name: str = "parameters"
    platform_mass: float = key(1.0, _TYPED_FACTOR)
    platform_inertia: float = key(1.0, _TYPED_FACTOR)
    link_mass: float = key(1.0, _TYPED_FACTOR)
    link_inertia: float = key(1.0, _TYPED_FACTOR)
    slider_effective_mass: float = key(1.0, _TYPED_FACTOR)
    viscous_friction: float = key(1.0, _TYPED_FACTOR)
    # Draw each factor per replicate: times 1 + U(-spread, spread).
    random: bool = setting(ModelError, "random")
    spread: float = setting(ModelError, "spread", applies=_RANDOM)
    seed: int = setting(ModelError, "seed", applies=_RANDOM)


@dataclass
class CalibrationMismatchConfig(MismatchConfig):
    """The controller's geometry off by calibration errors."""

    name: str = "calibration"
    # rad each: within 0.1 rad (5.7 deg), far beyond a calibration error
    guide_angle_offsets: list[float] = setting(
        ModelError, "guide_angle_offsets", low=-_ANGLE, high=_ANGLE
    )
    # m, added to L: within 2 cm (a tenth of the paper's 0.2 m link)
    link_length_error: float = setting(ModelError, "link_length_error", low=-_LENGTH, high=_LENGTH)
    # m, 3 x 2, each within 2 cm
    platform_joint_errors: list[Any] = setting(
        ModelError, "platform_joint_errors", low=-_LENGTH, high=_LENGTH
    )
    # Add uniform errors within the spreads, per replicate.
    random: bool = setting(ModelError, "random")
    angle_spread: float = setting(ModelError, "angle_spread", applies=_RANDOM, high=_ANGLE)  # rad
    length_spread: float = setting(ModelError, "length_spread", applies=_RANDOM, high=_LENGTH)  # m
    joint_spread: float = setting(ModelError, "joint_spread", applies=_RANDOM, high=_LENGTH)  # m
    seed: int = setting(ModelError, "seed", applies=_RANDOM)


def _parameters(values: Checked) -> ModelError:
    factors = tuple(values[name] for name in PARAMETER_NAMES)
    return ModelError(kind="parameters", factors=factors, **values.as_settings())


GROUP = Group(
    "mismatch",
    "a model error",
    {
        "none": Option(NoMismatchConfig, calls(ModelError)),
        "parameters": Option(ParameterMismatchConfig, _parameters),
        "calibration": Option(CalibrationMismatchConfig, calls(ModelError, kind="calibration")),
    },
)


def build_mismatch(cfg: DictConfig) -> ModelError:
    """The controller's model error (the ``mismatch`` group; its kind is its schema)."""
    return build(GROUP, cfg)
