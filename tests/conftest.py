"""Shared fixtures and strategies."""

import fcntl
import os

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
def compiled_core(tmp_path_factory):
    """Compile the numeric core into numba's cache before any test runs, so that the
    ``prr-run`` subprocesses of the CLI tests load it instead of each compiling it (a minute
    of CPU time per control law) at the same time.

    The warm-up runs are shared out between pytest-xdist's workers: each compiles its share
    first, under a lock per run (a file in the directory the workers' temporary directories
    share), then takes the others' locks in turn and loads what they compiled. Each worker
    compiling everything, as before, cost an empty cache (CI) about 450 s of both cores.
    """
    from prr_experiments.warm import WARM_RUNS, warm_core

    count = int(os.environ.get("PYTEST_XDIST_WORKER_COUNT", "1"))
    worker = os.environ.get("PYTEST_XDIST_WORKER", "gw0")
    index = int(worker.removeprefix("gw")) if worker.startswith("gw") else 0
    order = list(range(index, len(WARM_RUNS), count))
    order += [run for run in range(len(WARM_RUNS)) if run not in order]
    locks = tmp_path_factory.getbasetemp().parent
    for run in order:
        with (locks / f"warm-{run}.lock").open("w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            warm_core((WARM_RUNS[run],))
