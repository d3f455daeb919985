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
