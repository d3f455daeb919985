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

from prr_experiments.allowed import SEED, Number, Numbers, OneOf, check_fields, limited
from prr_experiments.robot import PARAMETER_NAMES, PRRRobot, RobotGeometry
from prr_experiments.robot.geometry import rotated_guides

MISMATCH_KINDS = ("none", "parameters", "calibration")


#: A factor on a nominal parameter (a random one is drawn as the factor times
#: ``1 + U(-spread, spread)``, so the config, which caps what is typed, reads this).
FACTOR = Number(0.0, low_open=True)
#: The calibration error of ``L`` (m); the config caps what is typed, a drawn one may exceed it.
LENGTH_ERROR = Number(unit="m")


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

    kind: str = limited("none", OneOf(MISMATCH_KINDS))
    factors: tuple[float, ...] = limited(
        (1.0,) * 6, Numbers((6,), each=FACTOR, each_text="each > 0")
    )
    guide_angle_offsets: tuple[float, float, float] = limited(
        (0.0, 0.0, 0.0), Numbers((3,), "angles (rad)")
    )
    link_length_error: float = limited(0.0, LENGTH_ERROR)
    platform_joint_errors: tuple[tuple[float, float], ...] = limited(
        ((0.0, 0.0),) * 3, Numbers((3, 2), "numbers (m)")
    )
    random: bool = False
    spread: float = limited(0.1, Number(0.0, 1.0, high_open=True))
    angle_spread: float = limited(math.radians(0.5), Number(0.0, 1.0, unit="rad"))
    length_spread: float = limited(0.0005, Number(0.0, 0.1, unit="m"))
    joint_spread: float = limited(0.0005, Number(0.0, 0.1, unit="m"))
    seed: int = limited(0, SEED)

    def __post_init__(self) -> None:
        check_fields(self, "mismatch")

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
        model_geometry = RobotGeometry(
            geometry.guide_points,
            rotated_guides(geometry.guide_directions, error.guide_angle_offsets),
            geometry.platform_joints + np.asarray(error.platform_joint_errors),
            geometry.link_length + error.link_length_error,
            geometry.branches,
            geometry.stroke_limits,
            geometry.link_length_errors,
        )
        model = replace(robot, geometry=model_geometry)
        return model, model.theta
    return robot, robot.theta


__all__ = [
    "FACTOR",
    "LENGTH_ERROR",
    "MISMATCH_KINDS",
    "PARAMETER_NAMES",
    "ModelError",
    "controller_model",
]
