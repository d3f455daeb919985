"""Where a sweep's job directories are, what files a job holds, and the order of jobs.

A job directory is a subdirectory of the sweep holding ``.hydra/``, ``metrics.json`` or the
launcher's ``job_failure.json``. Hydra numbers its jobs; reports list them by number.
"""

from __future__ import annotations

import math
from pathlib import Path

import pandas as pd

from prr_experiments.io import JOB_FAILURE_FILE, METRICS_FILE

CONFIG = Path(".hydra") / "config.yaml"
OVERRIDES = Path(".hydra") / "overrides.yaml"
HYDRA = Path(".hydra") / "hydra.yaml"
METRICS = Path(METRICS_FILE)
#: The launcher's record of a job that ended without metrics.json (a failed SLURM job).
JOB_FAILURE = Path(JOB_FAILURE_FILE)
#: The sweep's own record of its config and command line, beside the job directories.
MULTIRUN = Path("multirun.yaml")


class SweepDirError(Exception):
    """The sweep directory does not exist, cannot be listed or holds no job directory."""


def job_dirs(sweep_dir: Path) -> list[Path]:
    """The job directories of a sweep, in name order.

    Raises
    ------
    SweepDirError
        If ``sweep_dir`` is not a directory, cannot be listed, or holds no job directory.
    """
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        why = "is a file, not a directory" if sweep_dir.exists() else "does not exist"
        raise SweepDirError(f"sweep directory {sweep_dir} {why}")
    try:
        children = sorted(sweep_dir.iterdir())
    except OSError as error:
        raise SweepDirError(f"sweep directory {sweep_dir} cannot be listed: {error}") from error
    jobs = [
        child
        for child in children
        if child.is_dir()
        and any((child / name).exists() for name in (Path(".hydra"), METRICS, JOB_FAILURE))
    ]
    if not jobs:
        raise SweepDirError(
            f"sweep directory {sweep_dir} holds no job directory "
            f"(a subdirectory with {CONFIG} or {METRICS})"
        )
    return jobs


def job_order(name: str) -> tuple[float, str]:
    """The sort key of a job by its directory name: numbered jobs by number (Hydra's 0, 1, ...,
    10 rather than the name order 0, 1, 10, 2), then the others by name."""
    try:
        number = float(name)
    except ValueError:
        return math.inf, name
    return (number, name) if math.isfinite(number) else (math.inf, name)


def in_job_order(frame: pd.DataFrame) -> pd.DataFrame:
    """The rows of ``frame`` sorted by :func:`job_order` of their ``job`` column, renumbered."""
    ordered = frame.sort_values("job", key=lambda jobs: jobs.map(job_order), kind="stable")
    return ordered.reset_index(drop=True)
