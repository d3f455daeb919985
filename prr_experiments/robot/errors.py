"""Exceptions raised by the robot model.

Each kinematic failure has its own class so that callers (trajectory checks, the simulator's
run statuses, the CLI) can tell an unreachable pose from the two kinds of singularity.
"""


class KinematicsError(ValueError):
    """Base class of every kinematic failure of the P-R-R model."""


class UnreachablePoseError(KinematicsError):
    """A platform pose that no assembly of the mechanism reaches (``L^2 - p_i^2 < 0``)."""


class StrokeLimitError(KinematicsError):
    """A slider position outside its guide's stroke limits."""


class GuideSingularityError(KinematicsError):
    """Type (i) singularity: a link nearly perpendicular to its guide, ``J_P`` blows up."""


class PlatformSingularityError(KinematicsError):
    """Type (ii) singularity: ``J_P^-1`` loses rank, the platform moves with locked sliders."""


class ForwardKinematicsError(KinematicsError):
    """Forward kinematics did not converge to a pose consistent with the slider positions."""
