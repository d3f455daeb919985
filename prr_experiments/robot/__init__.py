"""The P-R-R robot model: geometry, kinematics, dynamics and linear parameterization."""

from prr_experiments.robot.errors import (
    ForwardKinematicsError,
    GuideSingularityError,
    KinematicsError,
    PlatformSingularityError,
    StrokeLimitError,
    UnreachablePoseError,
)
from prr_experiments.robot.geometry import (
    ESTIMABLE_PARAMETER_NAMES,
    PARAMETER_NAMES,
    RobotGeometry,
    RobotParameters,
)
from prr_experiments.robot.model import PRRRobot

__all__ = [
    "ESTIMABLE_PARAMETER_NAMES",
    "PARAMETER_NAMES",
    "ForwardKinematicsError",
    "GuideSingularityError",
    "KinematicsError",
    "PRRRobot",
    "PlatformSingularityError",
    "RobotGeometry",
    "RobotParameters",
    "StrokeLimitError",
    "UnreachablePoseError",
]
