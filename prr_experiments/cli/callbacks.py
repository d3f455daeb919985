"""Hydra callbacks of ``prr-run`` sweeps: progress and the end-of-sweep report.

Registered in ``conf/config.yaml`` under ``hydra.callbacks``. Jobs never raise (failures are
run statuses), so Hydra always reaches ``on_multirun_end``; if a sweep is killed,
``prr-report <sweep_dir>`` builds the same report from what finished.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from hydra.core.override_parser.overrides_parser import OverridesParser
from hydra.experimental.callback import Callback
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

PROGRESS_FILE = "progress.json"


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


def recorded_total(sweep_dir: Path) -> int | None:
    """The number of runs :meth:`SweepCallback.on_multirun_start` recorded, None if unknown."""
    try:
        return int(json.loads((sweep_dir / PROGRESS_FILE).read_text())["total"])
    except (OSError, ValueError, KeyError, TypeError):
        return None


class SweepCallback(Callback):
    """Prints ``done / total`` after each job and writes the report at the end of a sweep."""

    def on_multirun_start(self, config: DictConfig, **kwargs) -> None:
        sweep_dir = Path(config.hydra.sweep.dir)
        sweep_dir.mkdir(parents=True, exist_ok=True)
        total = count_jobs(config)
        (sweep_dir / PROGRESS_FILE).write_text(json.dumps({"total": total}) + "\n")
        print(f"prr-run: sweep of {total} runs in {sweep_dir}", flush=True)

    def on_job_end(self, config: DictConfig, job_return, **kwargs) -> None:
        if config.hydra.mode != RunMode.MULTIRUN:
            return
        sweep_dir = Path(config.hydra.runtime.output_dir).parent
        total = recorded_total(sweep_dir) or "?"
        finished, failed = sweep_progress(sweep_dir)
        print(f"prr-run: progress {finished}/{total} runs done, {failed} failed", flush=True)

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
