"""Shared fixtures and strategies."""

import numpy as np
import pytest
from hypothesis import strategies as st

from prr_experiments.robot import PRRRobot


@pytest.fixture(scope="session")
def robot() -> PRRRobot:
    return PRRRobot.default()


def workspace_poses():
    """Hypothesis strategy: poses around the paper's workspace (m, m, rad)."""
    return st.tuples(
        st.floats(-0.03, 0.04), st.floats(-0.03, 0.03), st.floats(np.deg2rad(-20), np.deg2rad(80))
    ).map(np.array)


def pose_rates():
    """Hypothesis strategy: platform velocities (m/s, m/s, rad/s) of the paper's magnitude."""
    return st.tuples(st.floats(-2, 2), st.floats(-2, 2), st.floats(-90, 90)).map(np.array)


@pytest.fixture(scope="session", autouse=True)
def compiled_core():
    """Compile the numeric core once per test process before any test runs, so that the
    ``prr-run`` subprocesses of the CLI tests load it from numba's cache instead of each
    compiling it (tens of seconds) at the same time."""
    from prr_experiments.warm import warm_core

    warm_core()
