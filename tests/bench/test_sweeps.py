"""prr-bench's per-job figure of a serial sweep: the median cycle between jobs' ends."""

import os

import pytest

from prr_experiments.bench.sweeps import job_cycle_s


def _sweep(folder, ends):
    """Job directories 0..n-1 whose metrics.json were written at ``ends`` (s)."""
    for number, end in enumerate(ends):
        job = folder / str(number)
        job.mkdir()
        (job / "metrics.json").write_text("{}")
        os.utime(job / "metrics.json", (end, end))
    (folder / "multirun.yaml").write_text("")  # not a job


def test_the_cycle_is_the_median_gap_between_consecutive_jobs_in_job_order(tmp_path):
    # Job 0 loads the core (it ends late after the start, which is not a gap); one later
    # job was slow. Directory names sort as text 0, 1, 10, 11, 2, ...: the order must be
    # the jobs' numbers.
    ends = [100.0]
    for gap in [0.030, 0.031, 0.029, 0.5, 0.030, 0.032, 0.028, 0.030, 0.031, 0.029, 0.030]:
        ends.append(ends[-1] + gap)
    _sweep(tmp_path, ends)
    assert job_cycle_s(tmp_path) == pytest.approx(0.030, abs=1e-6)


def test_a_sweep_too_short_for_a_cycle_is_refused_with_its_count(tmp_path):
    _sweep(tmp_path, [1.0, 2.0])
    with pytest.raises(ValueError, match="holds 2 finished jobs; a cycle needs 3"):
        job_cycle_s(tmp_path)
