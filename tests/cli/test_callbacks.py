"""The sweep callbacks' progress line: counts, bar, time left."""

from prr_experiments.cli.callbacks import progress_line


def test_time_left_is_the_remaining_runs_at_the_rate_so_far():
    # 10 runs in 20 s: 2 s a run, 30 runs left.
    assert progress_line(10, 1, 40, 20.0) == (
        "progress 10/40 runs done, 1 failed [#####...............] 25 %, "
        "0:00:20 elapsed, about 0:01:00 left"
    )


def test_runs_finished_before_a_resume_do_not_count_in_the_rate():
    # 30 runs were done before; 5 more in 50 s: 10 s a run, 5 left.
    line = progress_line(35, 0, 40, 50.0, finished_before=30)
    assert line.endswith("0:00:50 elapsed, about 0:00:50 left")


def test_no_estimate_before_the_first_run_or_after_the_last_or_without_a_total():
    assert progress_line(0, 0, 4, 3.0).endswith("[....................] 0 %, 0:00:03 elapsed")
    assert progress_line(4, 0, 4, 3723.0).endswith("100 %, 1:02:03 elapsed")
    assert progress_line(3, 0, None, 9.0) == "progress 3/? runs done, 0 failed"


def _finish(sweep_dir, name, status, mtime=None):
    import json
    import os

    run_dir = sweep_dir / name
    run_dir.mkdir()
    (run_dir / "metrics.json").write_text(json.dumps({"status": status}))
    if mtime is not None:
        os.utime(run_dir / "metrics.json", (mtime, mtime))
    return run_dir


def test_each_job_counts_itself_once_in_the_ledger(tmp_path):
    from prr_experiments.cli.callbacks import ledger_progress, record_job_end

    start = 1_000_000.0
    for name, status in (("0", "completed"), ("1", "failed"), ("2", "invalid_config")):
        record_job_end(tmp_path, _finish(tmp_path, name, status), start)
    record_job_end(tmp_path, tmp_path / "0", start)  # the same job again: still one run
    assert ledger_progress(tmp_path) == (3, 2)
    # A run that finished before the sweep started (skipped by resume=true) is not its own.
    record_job_end(tmp_path, _finish(tmp_path, "3", "completed", mtime=start - 1), start)
    (tmp_path / "4").mkdir()
    record_job_end(tmp_path, tmp_path / "4", start)  # no metrics.json: not finished
    assert ledger_progress(tmp_path) == (3, 2)


def _append_lines(sweep_dir, first: int, count: int) -> None:
    from prr_experiments.cli.callbacks import record_job_end

    for index in range(first, first + count):
        record_job_end(sweep_dir, sweep_dir / str(index), 0.0)


def test_jobs_ending_at_once_in_two_processes_keep_every_line_whole(tmp_path):
    import multiprocessing

    from prr_experiments.cli.callbacks import LEDGER_FILE, ledger_progress

    for index in range(400):
        _finish(tmp_path, str(index), "completed" if index % 4 else "failed")
    workers = [
        multiprocessing.get_context("spawn").Process(
            target=_append_lines, args=(tmp_path, first, 200)
        )
        for first in (0, 200)
    ]
    for worker in workers:
        worker.start()
    for worker in workers:
        worker.join(timeout=120)
        assert worker.exitcode == 0
    lines = (tmp_path / LEDGER_FILE).read_text().splitlines()
    assert sorted(lines, key=lambda line: int(line.split()[0])) == [
        f"{index} {'completed' if index % 4 else 'failed'}" for index in range(400)
    ]
    assert ledger_progress(tmp_path) == (400, 100)
