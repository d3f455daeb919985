"""Hydra callbacks of ``prr-run`` sweeps: progress and the end-of-sweep report.

Registered in ``conf/config.yaml`` under ``hydra.callbacks``. Jobs never raise (failures are
run statuses), so Hydra always reaches ``on_multirun_end``; if a sweep is killed,
``prr-report <sweep_dir>`` builds the same report from what finished.

Progress: each job that ends appends one line (its directory and whether it failed) to the
sweep's ``progress.log`` and counts that file's lines, whatever process or node it ran in;
reading every job's ``metrics.json`` after every job instead would cost a 1,000-job sweep half
a million file reads. The runs that finished before a resumed sweep are counted once, at its
start.
"""

from __future__ import annotations

import json
import os
import sys
import time
from pathlib import Path

from hydra.core.global_hydra import GlobalHydra
from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from prr_experiments.cli.resume import finished_metrics
from prr_experiments.cli.tracking import end_sweep, has_parent, start_sweep
from prr_experiments.config.checks import ConfigError
from prr_experiments.config.groups.tracking import build_tracking
from prr_experiments.io import FOLDER_NAME, JOB_FAILURE_FILE, METRICS_FILE, is_folder_name

PROGRESS_FILE = "progress.json"
#: One line per job ended in this sweep: ``<job directory> <completed|failed>``.
LEDGER_FILE = "progress.log"
#: Characters of the text progress bar.
BAR_WIDTH = 20
#: Exit statuses of a sweep whose report cannot be written, and of one with unfinished jobs
#: (a worker killed, ...): its finished jobs are kept.
EXIT_CANNOT_WRITE = 1
EXIT_UNFINISHED = 1


def count_jobs(config: DictConfig) -> int:
    """Number of jobs the basic sweeper expands: sweeper params and command-line overrides
    (a ``glob(...)`` expanded by Hydra's config loader, where Hydra is running)."""
    by_key: dict[str, str] = {}
    params = OmegaConf.select(config, "hydra.sweeper.params") or {}
    for key, value in params.items():
        by_key[key] = f"{key}={value}"
    for override in config.hydra.overrides.task:
        key = override.split("=", 1)[0].lstrip("+~")
        by_key[key] = override
    hydra = GlobalHydra.instance()
    parser = OverridesParser.create(
        config_loader=hydra.config_loader() if hydra.is_initialized() else None
    )
    total = 1
    for override in parser.parse_overrides(list(by_key.values())):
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


def resumed_runs(sweep_dir: Path) -> tuple[int, int]:
    """``(runs resume=true skips, of them failed)``: those with a readable ``metrics.json``."""
    finished = failed = 0
    for path in sweep_dir.glob(f"*/{METRICS_FILE}"):
        metrics = finished_metrics(path)
        if metrics is not None:
            finished += 1
            failed += metrics["status"] != "completed"
    return finished, failed


def record_job_end(sweep_dir: Path, run_dir: Path, since: float) -> None:
    """Append job ``run_dir``'s line to the ledger, unless it has no ``metrics.json`` (not
    finished) or had it before the sweep started at ``since`` (s since the epoch: a run that
    finished before a resumed sweep, counted at the start)."""
    metrics = run_dir / METRICS_FILE
    try:
        if metrics.stat().st_mtime < since:
            return
        failed = json.loads(metrics.read_text()).get("status") != "completed"
    except FileNotFoundError:
        return
    except (OSError, ValueError, AttributeError):
        failed = True
    line = f"{run_dir.name} {'failed' if failed else 'completed'}\n".encode()
    # One write with O_APPEND: the lines of jobs ending at once in other processes stay whole.
    handle = os.open(sweep_dir / LEDGER_FILE, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o666)
    try:
        os.write(handle, line)
    finally:
        os.close(handle)


def ledger_progress(sweep_dir: Path) -> tuple[int, int]:
    """``(runs ended, of them failed)`` in this sweep, from its ledger."""
    try:
        lines = (sweep_dir / LEDGER_FILE).read_text().splitlines()
    except OSError:
        return 0, 0
    ended = {}
    for line in lines:
        name, _, status = line.partition(" ")
        ended[name] = status
    return len(ended), sum(status != "completed" for status in ended.values())


def recorded_total(sweep_dir: Path) -> int | None:
    """The number of runs :meth:`SweepCallback.on_multirun_start` recorded, None if unknown."""
    try:
        return int(json.loads((sweep_dir / PROGRESS_FILE).read_text())["total"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


def unfinished_runs(sweep_dir: Path, total: int) -> int:
    """How many of a sweep's ``total`` jobs left no result: neither ``metrics.json`` nor the
    SLURM launcher's ``job_failure.json`` (their process was killed before they ended)."""
    ended: set[Path] = set()
    for name in (METRICS_FILE, JOB_FAILURE_FILE):
        ended.update(path.parent for path in sweep_dir.glob(f"*/{name}"))
    return total - len(ended)


def _check_report(config: DictConfig) -> None:
    """Refuse, before the sweep's first job, a report that would be written outside
    ``report.out_root`` or into a file (exit status 2, as for every bad input)."""
    name, out_root = config.report.name, Path(config.report.out_root)
    problem = None
    if name is not None and not is_folder_name(str(name)):
        problem = f"report.name = {name!r} is not allowed: {FOLDER_NAME} inside report.out_root"
    elif any(path.exists() and not path.is_dir() for path in (out_root, *out_root.parents)):
        problem = f"report.out_root = {str(out_root)!r} is not allowed: a folder, not a file"
    if problem and config.report.enabled:
        print(f"prr-run: error: {problem}", file=sys.stderr, flush=True)
        sys.exit(2)


def _start_tracking(config: DictConfig, sweep_dir: Path) -> None:
    """The sweep's parent run (``tracking``), before its first job; a tracking node that is
    not allowed exits with status 2, as every bad input does."""
    try:
        settings = build_tracking(config.tracking)
    except ConfigError as error:
        print(f"prr-run: error: {error}", file=sys.stderr, flush=True)
        sys.exit(2)
    if settings is not None:
        start_sweep(settings, config, sweep_dir)


def _write_report(config: DictConfig, sweep_dir: Path) -> Path:
    """Write the end-of-sweep report and return its folder; exit with status 1 when it cannot
    be written (the runs are kept)."""
    from prr_experiments.reports.sweep import broken_run_lines, write_sweep_report

    try:
        report = write_sweep_report(sweep_dir, config.report.name, Path(config.report.out_root))
    except OSError as error:
        print(
            f"prr-run: error: cannot write the sweep report, {error.filename}: "
            f"{error.strerror}; the runs are kept: prr-report {sweep_dir} writes it",
            file=sys.stderr,
            flush=True,
        )
        sys.exit(EXIT_CANNOT_WRITE)
    for line in broken_run_lines(report.broken, "prr-run"):
        print(line, file=sys.stderr, flush=True)
    print(f"prr-run: sweep report in {report.report_dir}/report.md (and report.html)", flush=True)
    return report.report_dir


def _end_tracking(config: DictConfig, sweep_dir: Path, report_dir: Path | None) -> None:
    """End the tracker's parent run with the sweep's counts, if the sweep has one (reading
    every job's ``metrics.json`` once, only then)."""
    # A parent file left by an earlier tracked sweep in the same folder is not this sweep's.
    if build_tracking(config.tracking) is None or not has_parent(sweep_dir):
        return
    total = recorded_total(sweep_dir) or 0
    finished, failed = sweep_progress(sweep_dir)
    counts = {"runs": total, "finished": finished, "failed": failed}
    counts["unfinished"] = unfinished_runs(sweep_dir, total)
    end_sweep(sweep_dir, counts, report_dir)


class SweepCallback(Callback):
    """Prints ``done / total``, a bar and the time left after each job, writes the report at
    the end of a sweep, and starts and ends its tracker's parent run (``tracking``)."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        _check_report(config)
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        _start_tracking(config, sweep_dir)
        total = count_jobs(config)
        finished, failed = resumed_runs(sweep_dir) if config.resume else (0, 0)
        # The start time and the runs already done (resume=true) give the time left.
        start = {
            "total": total,
            "start": time.time(),
            "finished_before": finished,
            "failed_before": failed,
        }
        (sweep_dir / PROGRESS_FILE).write_text(json.dumps(start) + "\n")
        (sweep_dir / LEDGER_FILE).write_text("")
        print(f"prr-run: sweep of {total} runs in {sweep_dir}", flush=True)

    def on_job_end(self, config: DictConfig, job_return, **kwargs) -> None:
        if config.hydra.mode != RunMode.MULTIRUN:
            return
        run_dir = Path(config.hydra.runtime.output_dir)
        sweep_dir = run_dir.parent
        try:
            start = json.loads((sweep_dir / PROGRESS_FILE).read_text())
            total, started = int(start["total"]), float(start["start"])
            before = int(start.get("finished_before", 0)), int(start.get("failed_before", 0))
        except (OSError, ValueError, KeyError, TypeError):
            total, started, before = None, 0.0, (0, 0)
        record_job_end(sweep_dir, run_dir, started)
        ended, failed = ledger_progress(sweep_dir)
        elapsed = time.time() - started if started else 0.0
        line = progress_line(ended + before[0], failed + before[1], total, elapsed, before[0])
        print(f"prr-run: {line}", flush=True)

    def on_multirun_end(self, config: DictConfig, **kwargs) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        report_dir = None
        try:
            report_dir = _write_report(config, sweep_dir) if config.report.enabled else None
        finally:
            _end_tracking(config, sweep_dir, report_dir)  # also when the report cannot be written
        if report_dir is None:
            return
        unfinished = unfinished_runs(sweep_dir, recorded_total(sweep_dir) or 0)
        if unfinished > 0:
            print(
                f"prr-run: {unfinished} of the sweep's jobs did not finish (the report lists "
                f"them); rerun the same command with hydra.sweep.dir={sweep_dir} resume=true "
                "to run only those",
                file=sys.stderr,
                flush=True,
            )
            sys.exit(EXIT_UNFINISHED)
