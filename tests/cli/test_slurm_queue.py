"""Reading squeue's answer (no SLURM needed)."""

import pytest

from prr_experiments.cli.slurm_queue import ENDED_STATES, RUNNING_STATES, parse_squeue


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
