import numpy as np
import pytest

from prr_experiments.robot import PRRRobot, RobotGeometry

#: Per-leg link-length errors (m), large enough that a kernel using the nominal L would fail
#: the identities by far more than their tolerances (a population's are +-0.2 mm).
UNEVEN_LINKS = np.array([1e-3, -2e-3, 5e-4])


def uneven_robot() -> PRRRobot:
    """The default robot with a different link length on each leg."""
    nominal = PRRRobot.default()
    geometry = nominal.geometry
    return PRRRobot(
        RobotGeometry(
            geometry.guide_points,
            geometry.guide_directions,
            geometry.platform_joints,
            geometry.link_length,
            geometry.branches,
            geometry.stroke_limits,
            UNEVEN_LINKS,
        ),
        nominal.parameters,
    )


@pytest.fixture(params=["equal links", "uneven links"], scope="module")
def any_robot(request) -> PRRRobot:
    """The default robot, and one whose three links differ in length."""
    return PRRRobot.default() if request.param == "equal links" else uneven_robot()
