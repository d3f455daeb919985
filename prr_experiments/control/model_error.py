"""Model errors (SPEC 13): the controller's model of the robot differs from the plant.

The plant is the robot of the ``robot`` group; the controller is built on
:func:`controller_model` of it: its nominal parameters scaled by per-parameter factors
(``parameters``), or its geometry off by calibration errors (``calibration``), by given or
random amounts (uniform within the stated spreads, drawn per replicate from the seed).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from prr_experiments.robot import PARAMETER_NAMES, PRRRobot, RobotGeometry

MISMATCH_KINDS = ("none", "parameters", "calibration")


def _finite(name: str, values, shape) -> np.ndarray:
    array = np.asarray(values, dtype=float)
    if array.shape != shape or not np.all(np.isfinite(array)):
        raise ValueError(
            f"{name} = {array.tolist()} is not allowed: finite values of shape {shape}"
        )
    return array


@dataclass(frozen=True)
class ModelError:
    """How the controller's model differs from the plant.

    Parameters
    ----------
    kind : {"none", "parameters", "calibration"}
    factors : 6 floats
        ``parameters``: the controller's nominal ``theta`` is the plant's times these, in the
        order of ``PARAMETER_NAMES`` (each > 0).
    guide_angle_offsets : 3 floats
        ``calibration``: each guide's direction in the controller's model is rotated by this
        (rad).
    link_length_error : float
        ``calibration``: added to ``L`` in the controller's model (m).
    platform_joint_errors : 3 x 2 floats
        ``calibration``: added to each platform joint ``b_i`` in the controller's model (m).
    random : bool
        Draw the errors per replicate: factors times ``1 + U(-spread, spread)``; offsets plus
        ``U(-angle_spread, angle_spread)``, ``U(-length_spread, length_spread)``,
        ``U(-joint_spread, joint_spread)`` per component.
    spread, angle_spread, length_spread, joint_spread : float
        The random magnitudes (relative; rad; m; m).
    seed : int
        Seed of the random draws (replicate r uses ``seed + r``).
    """

    kind: str = "none"
    factors: tuple[float, ...] = (1.0,) * 6
    guide_angle_offsets: tuple[float, float, float] = (0.0, 0.0, 0.0)
    link_length_error: float = 0.0
    platform_joint_errors: tuple[tuple[float, float], ...] = ((0.0, 0.0),) * 3
    random: bool = False
    spread: float = 0.1
    angle_spread: float = math.radians(0.5)
    length_spread: float = 0.0005
    joint_spread: float = 0.0005
    seed: int = 0

    def __post_init__(self) -> None:
        if self.kind not in MISMATCH_KINDS:
            raise ValueError(
                f"mismatch.kind = {self.kind!r} is not allowed; allowed: {list(MISMATCH_KINDS)}"
            )
        factors = _finite("mismatch.factors", self.factors, (6,))
        if np.any(factors <= 0):
            raise ValueError(f"mismatch.factors = {factors.tolist()} is not allowed: each > 0")
        _finite("mismatch.guide_angle_offsets", self.guide_angle_offsets, (3,))
        _finite("mismatch.platform_joint_errors", self.platform_joint_errors, (3, 2))
        if not math.isfinite(self.link_length_error):
            raise ValueError(
                f"mismatch.link_length_error = {self.link_length_error!r} is not allowed: finite"
            )
        if not 0.0 <= self.spread < 1.0:
            raise ValueError(f"mismatch.spread = {self.spread!r} is not allowed: in [0, 1)")
        for name in ("angle_spread", "length_spread", "joint_spread"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value >= 0):
                raise ValueError(f"mismatch.{name} = {value!r} is not allowed: a number >= 0")

    def drawn(self, replicate: int) -> ModelError:
        """The errors of ``replicate`` (itself unless ``random``)."""
        if not self.random or self.kind == "none":
            return self
        rng = np.random.default_rng(self.seed + replicate)
        if self.kind == "parameters":
            scale = 1.0 + rng.uniform(-self.spread, self.spread, 6)
            return replace(
                self, factors=tuple((np.asarray(self.factors) * scale).tolist()), random=False
            )
        angles = np.asarray(self.guide_angle_offsets) + rng.uniform(-1, 1, 3) * self.angle_spread
        length = self.link_length_error + rng.uniform(-1, 1) * self.length_spread
        joints = (
            np.asarray(self.platform_joint_errors) + rng.uniform(-1, 1, (3, 2)) * self.joint_spread
        )
        return replace(
            self,
            guide_angle_offsets=tuple(angles.tolist()),
            link_length_error=float(length),
            platform_joint_errors=tuple(map(tuple, joints.tolist())),
            random=False,
        )


def controller_model(
    robot: PRRRobot, error: ModelError, replicate: int = 0
) -> tuple[PRRRobot, np.ndarray]:
    """The controller's model of ``robot`` and its nominal ``theta`` (6,) under ``error``.

    Raises
    ------
    ValueError
        The calibration errors make a geometry that is not a robot (``L <= 0``, ...).
    """
    error = error.drawn(replicate)
    if error.kind == "parameters":
        return robot, robot.theta * np.asarray(error.factors)
    if error.kind == "calibration":
        geometry = robot.geometry
        angles = np.asarray(error.guide_angle_offsets)
        cos, sin = np.cos(angles), np.sin(angles)
        directions = geometry.guide_directions
        rotated = np.column_stack(
            [
                cos * directions[:, 0] - sin * directions[:, 1],
                sin * directions[:, 0] + cos * directions[:, 1],
            ]
        )
        model_geometry = RobotGeometry(
            geometry.guide_points,
            rotated,
            geometry.platform_joints + np.asarray(error.platform_joint_errors),
            geometry.link_length + error.link_length_error,
            geometry.branches,
            geometry.stroke_limits,
        )
        model = replace(robot, geometry=model_geometry)
        return model, model.theta
    return robot, robot.theta


__all__ = ["MISMATCH_KINDS", "PARAMETER_NAMES", "ModelError", "controller_model"]
