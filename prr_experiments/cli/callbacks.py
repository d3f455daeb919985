"""Hydra callbacks of ``prr-run`` sweeps: progress and the end-of-sweep report.

Registered in ``conf/config.yaml`` under ``hydra.callbacks``. Jobs never raise (failures are
run statuses), so Hydra always reaches ``on_multirun_end``; if a sweep is killed,
``prr-report <sweep_dir>`` builds the same report from what finished.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

PROGRESS_FILE = "progress.json"
#: Characters of the text progress bar.
BAR_WIDTH = 20


def count_jobs(config: DictConfig) -> int:
    """Number of jobs the basic sweeper expands: sweeper params and command-line overrides."""
    by_key: dict[str, str] = {}
    params = OmegaConf.select(config, "hydra.sweeper.params") or {}
    for key, value in params.items():
        by_key[key] = f"{key}={value}"
    for override in config.hydra.overrides.task:
        key = override.split("=", 1)[0].lstrip("+~")
        by_key[key] = override
    total = 1
    for override in OverridesParser.create().parse_overrides(list(by_key.values())):
        if override.is_sweep_override():
            total *= len(list(override.sweep_string_iterator()))
    return total


def sweep_progress(sweep_dir: Path) -> tuple[int, int]:
    """``(finished runs, failed runs)`` from the ``metrics.json`` files of a sweep."""
    finished = failed = 0
    for path in sweep_dir.glob("*/metrics.json"):
        finished += 1
        try:
            failed += json.loads(path.read_text()).get("status") != "completed"
        except json.JSONDecodeError:
            failed += 1
    return finished, failed


def _clock(seconds: float) -> str:
    minutes, seconds = divmod(int(round(seconds)), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{seconds:02d}"


def progress_line(
    finished: int, failed: int, total: int | None, elapsed: float, finished_before: int = 0
) -> str:
    """One line of sweep progress: counts, a text bar and the time left.

    Parameters
    ----------
    finished, failed : int
        Runs with a ``metrics.json``, and those of them that did not complete.
    total : int or None
        Runs in the sweep; None if unknown (no bar, no estimate).
    elapsed : float
        Seconds since the sweep started (s).
    finished_before : int
        Runs that had finished before it started (a resumed sweep): not counted in the rate.

    Returns
    -------
    str
        ``progress 12/216 runs done, 0 failed [#---...] 6 %, 0:00:31 elapsed, about 0:08:47
        left``; the time left is the remaining runs at the rate of the runs done so far.
    """
    line = f"progress {finished}/{total if total is not None else '?'} runs done, {failed} failed"
    if not total:
        return line
    filled = round(BAR_WIDTH * min(finished / total, 1.0))
    line += f" [{'#' * filled}{'.' * (BAR_WIDTH - filled)}] {100 * finished / total:.0f} %"
    line += f", {_clock(elapsed)} elapsed"
    done_now = finished - finished_before
    if done_now > 0 and finished < total:
        line += f", about {_clock(elapsed / done_now * (total - finished))} left"
    return line


def recorded_total(sweep_dir: Path) -> int | None:
    """The number of runs :meth:`SweepCallback.on_multirun_start` recorded, None if unknown."""
    try:
        return int(json.loads((sweep_dir / PROGRESS_FILE).read_text())["total"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


class SweepCallback(Callback):
    """Prints ``done / total``, a bar and the time left after each job, and writes the report
    at the end of a sweep."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        total = count_jobs(config)
        finished, _ = sweep_progress(sweep_dir)
        # The start time and the runs already done (resume=true) give the time left.
        start = {"total": total, "start": time.time(), "finished_before": finished}
        (sweep_dir / PROGRESS_FILE).write_text(json.dumps(start) + "\n")
        print(f"prr-run: sweep of {total} runs in {sweep_dir}", flush=True)

    def on_job_end(self, config: DictConfig, job_return, **kwargs) -> None:
        if config.hydra.mode != RunMode.MULTIRUN:
            return
        sweep_dir = Path(config.hydra.runtime.output_dir).parent
        try:
            start = json.loads((sweep_dir / PROGRESS_FILE).read_text())
            total, started = int(start["total"]), float(start["start"])
            finished_before = int(start.get("finished_before", 0))
        except (OSError, ValueError, KeyError, TypeError):
            total, started, finished_before = None, time.time(), 0
        finished, failed = sweep_progress(sweep_dir)
        line = progress_line(finished, failed, total, time.time() - started, finished_before)
        print(f"prr-run: {line}", flush=True)

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        if not config.report.enabled:
            return
        from prr_experiments.reports.sweep import broken_run_lines, write_sweep_report

        sweep_dir = Path(config.hydra.sweep.dir)
        report = write_sweep_report(sweep_dir, config.report.name, Path(config.report.out_root))
        for line in broken_run_lines(report.broken, "prr-run"):
            print(line, file=sys.stderr, flush=True)
        print(
            f"prr-run: sweep report in {report.report_dir}/report.md (and report.html)", flush=True
        )
