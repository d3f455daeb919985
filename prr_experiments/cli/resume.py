"""``resume=true``: which jobs of a sweep finished before, and what they returned.

Shared by the job itself (:func:`prr_experiments.cli.run.run_job` skips a finished job) and
the SLURM launcher (which does not even submit one).
"""

from __future__ import annotations

import json
import math
from pathlib import Path


def finished_metrics(path: Path) -> dict | None:
    """The metrics of a job that finished before, None if it has to run.

    Parameters
    ----------
    path : pathlib.Path
        The job's ``metrics.json``.

    Returns
    -------
    dict or None
        The metrics; None when there is no file, or a file that a killed job left unreadable
        or without a ``status``.
    """
    try:
        metrics = json.loads(Path(path).read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return None
    return metrics if isinstance(metrics, dict) and "status" in metrics else None


def objective_value(metrics: dict, objective: str) -> float:
    """What a finished job returns to the sweeper: its objective, inf unless it completed."""
    value = metrics.get(objective)
    return float(value) if metrics.get("status") == "completed" and value is not None else math.inf
