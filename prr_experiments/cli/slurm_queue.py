"""What SLURM says about submitted jobs, from ``squeue`` (pure parsing plus one query).

``squeue`` rather than submitit's ``sacct``: ``sacct`` needs SLURM's accounting database,
which small clusters (and ``scripts/slurm-local.sh``) do not run; without it submitit never
learns that a job failed and waits forever. ``squeue --states=all`` shows every job the
controller still holds, finished ones included for ``MinJobAge`` (300 s by default).
"""

from __future__ import annotations

import math
import subprocess
import time
from collections.abc import Callable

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


def cancel(job_id: str) -> None:
    """``scancel`` one job or array task; a failure is ignored (the job may have ended)."""
    try:
        subprocess.run(["scancel", job_id], capture_output=True, timeout=60, check=False)
    except (OSError, subprocess.TimeoutExpired):
        pass


#: State of a job that has its result file, whatever SLURM says.
HAS_RESULT = "RESULT"
#: State of a job the controller forgot (purged after MinJobAge) without a result.
GONE = "GONE"
#: State of a job SLURM called running for longer than ``start_wait_s`` while its log never
#: appeared: its launch was lost (a slurmd restarted as the controller sent it), so it would
#: hold its slot as RUNNING until the node's next registration; it is cancelled.
LOST = "LOST"
# Polls in a row in which squeue answered but no longer listed a job without a result.
ABSENT_POLLS = 3


def wait_for_jobs(
    jobs: list,
    poll_s: float,
    result_wait_s: float,
    on_poll: Callable | None = None,
    start_wait_s: float = math.inf,
) -> dict[str, str]:
    """Poll SLURM until every submitit job has written its result or has ended.

    Parameters
    ----------
    jobs : list of submitit.Job
        Submitted jobs (``job_id``, ``paths.result_pickle``, ``paths.stdout``).
    poll_s : float
        Seconds between two ``squeue`` calls (> 0).
    result_wait_s : float
        Seconds to keep looking for a result file after SLURM says its job ended (a shared
        filesystem can show it late).
    on_poll : callable or None
        Called after each poll with the dict of states so far (job id to state).
    start_wait_s : float
        Seconds a job may be RUNNING (from the first poll that said so) before its log file
        (``paths.stdout``, which SLURM opens as the job starts) exists; after that it is
        :data:`LOST` and cancelled. Infinite: never.

    Returns
    -------
    dict of str to str
        Job id to its last state: :data:`HAS_RESULT` for a job with a result file, else the
        SLURM state it ended in (``FAILED``, ``CANCELLED``, ...), :data:`GONE` or :data:`LOST`.
    """
    states = {job.job_id: "PENDING" for job in jobs}
    absent = dict.fromkeys(states, 0)
    ended_at: dict[str, float] = {}
    running_since: dict[str, float] = {}
    waiting = list(jobs)
    while True:
        answered = query_states([job.job_id for job in waiting])
        now = time.monotonic()
        for job in waiting:
            if job.paths.result_pickle.exists():
                states[job.job_id] = HAS_RESULT
                continue
            if states[job.job_id] == LOST:
                pass  # cancelled: SLURM's CANCELLED would hide why
            elif job.job_id in answered:
                states[job.job_id] = answered[job.job_id]
                absent[job.job_id] = 0
            elif answered:
                absent[job.job_id] += 1
                if absent[job.job_id] >= ABSENT_POLLS:
                    states[job.job_id] = GONE
            if states[job.job_id] == "RUNNING":
                since = running_since.setdefault(job.job_id, now)
                if now - since > start_wait_s and not job.paths.stdout.exists():
                    cancel(job.job_id)
                    states[job.job_id] = LOST
            if states[job.job_id] in ENDED_STATES | {GONE, LOST}:
                ended_at.setdefault(job.job_id, now)
        waiting = [
            job
            for job in waiting
            if states[job.job_id] != HAS_RESULT
            and now - ended_at.get(job.job_id, now) <= result_wait_s
        ]
        if on_poll is not None:
            on_poll(states)
        if not waiting:
            return states
        ending = any(job.job_id in ended_at for job in waiting)
        time.sleep(min(poll_s, 1.0) if ending else poll_s)
