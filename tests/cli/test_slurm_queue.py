"""Reading squeue's answer (no SLURM needed)."""

from pathlib import Path
from types import SimpleNamespace

import pytest

from prr_experiments.cli import slurm_queue
from prr_experiments.cli.slurm_queue import (
    ENDED_STATES,
    HAS_RESULT,
    LOST,
    RUNNING_STATES,
    parse_squeue,
    wait_for_jobs,
)


def test_parse_squeue_reads_array_tasks_and_single_jobs():
    text = "12_0|COMPLETED\n12_1|RUNNING\n12_2|pending\n\n13|FAILED\n"
    assert parse_squeue(text) == {
        "12_0": "COMPLETED",
        "12_1": "RUNNING",
        "12_2": "PENDING",
        "13": "FAILED",
    }
    assert parse_squeue("") == {}


def test_parse_squeue_refuses_a_line_it_cannot_read():
    with pytest.raises(ValueError, match=r"squeue line 'garbage' is not '<job id>\|<STATE>'"):
        parse_squeue("12_0|COMPLETED\ngarbage\n")


def test_a_state_is_never_both_ended_and_running():
    assert not ENDED_STATES & RUNNING_STATES
    assert {"CANCELLED", "FAILED", "TIMEOUT", "OUT_OF_MEMORY", "NODE_FAIL"} <= ENDED_STATES


def _job(folder: Path, job_id: str, started: bool):
    """A stand-in for a submitit job: its id, result pickle and log (which exists once SLURM
    has started it)."""
    log = folder / f"{job_id}.out"
    if started:
        log.write_text("")
    return SimpleNamespace(
        job_id=job_id,
        paths=SimpleNamespace(result_pickle=folder / f"{job_id}.pkl", stdout=log),
    )


def test_a_job_running_without_its_log_past_start_wait_is_lost_and_cancelled(tmp_path, monkeypatch):
    """The dropped launch of issue 26, item 7: squeue says RUNNING, but SLURM never started
    the job (no log); after ``start_wait_s`` it is cancelled and reported :data:`LOST`, while
    a started job that writes its result is not touched."""
    lost = _job(tmp_path, "7_0", started=False)
    running = _job(tmp_path, "7_1", started=True)
    polls, cancelled = [], []

    def states(job_ids):
        polls.append(list(job_ids))
        if len(polls) == 3:  # the started job finishes
            running.paths.result_pickle.write_text("")
        return {"7_0": "CANCELLED" if cancelled else "RUNNING", "7_1": "RUNNING"}

    clock = iter(range(0, 1000, 10))  # each poll 10 s after the one before
    monkeypatch.setattr(slurm_queue, "query_states", states)
    monkeypatch.setattr(
        slurm_queue, "cancel", lambda job_id: cancelled.append((job_id, len(polls)))
    )
    monkeypatch.setattr(slurm_queue.time, "monotonic", lambda: next(clock))
    monkeypatch.setattr(slurm_queue.time, "sleep", lambda seconds: None)
    result = wait_for_jobs([lost, running], 1.0, 0.0, start_wait_s=25.0)
    assert result == {"7_0": LOST, "7_1": HAS_RESULT}
    # Once, at the fourth poll: RUNNING since 0 s, within the wait at 10 and 20 s, lost at 30 s
    # (SLURM's CANCELLED after it does not hide why).
    assert cancelled == [("7_0", 4)]


def test_without_start_wait_a_job_without_log_is_never_cancelled(tmp_path, monkeypatch):
    job = _job(tmp_path, "8_0", started=False)
    polls = []

    def states(job_ids):
        polls.append(job_ids)
        return {"8_0": "RUNNING" if len(polls) < 50 else "COMPLETED"}

    monkeypatch.setattr(slurm_queue, "query_states", states)
    monkeypatch.setattr(slurm_queue, "cancel", lambda job_id: pytest.fail("cancelled"))
    monkeypatch.setattr(slurm_queue.time, "sleep", lambda seconds: None)
    assert wait_for_jobs([job], 1.0, 0.0) == {"8_0": "COMPLETED"}
