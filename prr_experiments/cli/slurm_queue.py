"""What SLURM says about submitted jobs, from ``squeue`` (pure parsing plus one query).

``squeue`` rather than submitit's ``sacct``: ``sacct`` needs SLURM's accounting database,
which small clusters (and ``scripts/slurm-local.sh``) do not run; without it submitit never
learns that a job failed and waits forever. ``squeue --states=all`` shows every job the
controller still holds, finished ones included for ``MinJobAge`` (300 s by default).
"""

from __future__ import annotations

import subprocess

#: States after which a job never runs again (``squeue`` long names).
ENDED_STATES = frozenset(
    {
        "BOOT_FAIL",
        "CANCELLED",
        "COMPLETED",
        "DEADLINE",
        "FAILED",
        "NODE_FAIL",
        "OUT_OF_MEMORY",
        "PREEMPTED",
        "REVOKED",
        "TIMEOUT",
    }
)
#: States of a job that is still to run or running.
WAITING_STATES = frozenset({"PENDING", "CONFIGURING", "REQUEUED", "RESIZING", "SUSPENDED"})
RUNNING_STATES = frozenset({"RUNNING", "COMPLETING", "STAGE_OUT", "SIGNALING"})
SQUEUE_FORMAT = "%i|%T"


def parse_squeue(text: str) -> dict[str, str]:
    """Job states from ``squeue --noheader --array --format='%i|%T'`` output.

    Parameters
    ----------
    text : str
        One ``<job id>|<STATE>`` line per job or array task (``123`` or ``123_4``).

    Returns
    -------
    dict of str to str
        Job id to its upper-case state name.

    Raises
    ------
    ValueError
        If a line is not ``<job id>|<STATE>``.
    """
    states = {}
    for line in text.splitlines():
        if not line.strip():
            continue
        job_id, separator, state = line.strip().partition("|")
        if not separator or not job_id or not state:
            raise ValueError(f"squeue line {line!r} is not '<job id>|<STATE>'")
        states[job_id] = state.upper()
    return states


def query_states(job_ids: list[str]) -> dict[str, str]:
    """The states of the given jobs (array ids such as ``123``, or tasks ``123_4``).

    Jobs the controller no longer knows (purged after ``MinJobAge``) are absent from the
    result; so are all jobs when ``squeue`` fails (the caller tries again later).
    """
    if not job_ids:
        return {}
    arrays = sorted({job_id.split("_", 1)[0] for job_id in job_ids})
    command = ["squeue", "--noheader", "--array", "--states=all", f"--format={SQUEUE_FORMAT}"]
    command.append(f"--jobs={','.join(arrays)}")
    try:
        process = subprocess.run(command, capture_output=True, text=True, timeout=60)
    except (OSError, subprocess.TimeoutExpired):
        return {}
    if process.returncode != 0:
        return {}
    return parse_squeue(process.stdout)
