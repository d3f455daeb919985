"""``prr-run``: the Hydra app. A thin wrapper: :func:`main` checks the command line, Hydra
composes the config (:func:`hydra_main`), and :func:`run_job` calls
:func:`prr_experiments.experiment.run_experiment`. Bad input of any kind, in the command line
or in a config file, exits with status 2 and one line naming the key, the value and what is
allowed. Outputs that cannot be written (a folder that is not writable, a full disk) exit
with status 1 and one line naming the file, leaving no ``metrics.json`` that marks the run
finished; Ctrl-C exits with status 130, saying how to continue a sweep."""

from __future__ import annotations

import gc
import math
import os
import shutil
import sys
import time
from pathlib import Path

import hydra
from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode
from omegaconf import DictConfig, OmegaConf

from prr_experiments.cli.resume import finished_metrics, objective_value
from prr_experiments.cli.tracking import track_run
from prr_experiments.config.build import ConfigError
from prr_experiments.config.groups.tracking import build_tracking
from prr_experiments.config.schema import register_configs
from prr_experiments.experiment import ExperimentOutcome, run_experiment
from prr_experiments.io import write_figure, write_json, write_parquet
from prr_experiments.metrics import objective_names
from prr_experiments.overrides import COMPOSITION_ERRORS, check_overrides, explain
from prr_experiments.published import TABLE_2, TABLE_2_SOURCE
from prr_experiments.sim.interrupts import interruptible, raise_if_interrupted


def register_plugins() -> None:
    """Register prr-run's sweeper (:mod:`hydra_plugins.prr_sweeper`) and ``hydra/launcher=slurm``
    (:mod:`hydra_plugins.prr_slurm_launcher`) with Hydra.

    Hydra finds plugins by walking the ``hydra_plugins`` package's directories, which an
    editable install (an import hook) does not list; registering by hand works for both. The
    SLURM launcher is left out without the optional extra ``slurm`` (hydra-submitit-launcher).
    """
    from hydra.core.plugins import Plugins

    # The scan first: it executes the plugin modules it finds (Hydra's included) once more.
    plugins = Plugins.instance()
    from hydra_plugins.prr_sweeper.sweeper import PrrSweeper

    plugins.register(PrrSweeper)
    try:
        from hydra_plugins.prr_slurm_launcher.prr_slurm_launcher import PrrSlurmLauncher
    except ImportError:
        return
    plugins.register(PrrSlurmLauncher)


register_configs()
register_plugins()

SUMMARY_ROWS = (
    ("max x error (mm)", "x_err_max_mm"),
    ("max y error (mm)", "y_err_max_mm"),
    ("max phi error (deg)", "phi_err_max_deg"),
    ("max motor torque (N*m)", "torque_max_Nm"),
)


def summary_table(metrics: dict) -> str:
    """Our Table-2 values beside the paper's, as aligned text."""
    lines = [f"{'':26s}{'ours':>12s}{'paper':>12s}"]
    for label, key in SUMMARY_ROWS:
        ours = metrics.get(key, math.nan)
        lines.append(f"{label:26s}{ours:12.3f}{TABLE_2[key]:12.3f}")
    lines.append(f"(paper: {TABLE_2_SOURCE})")
    return "\n".join(lines)


def write_run_outputs(
    run_dir: Path, outcome: ExperimentOutcome, cfg: DictConfig, multirun: bool = False
) -> None:
    """Time series, figures, the animation (``output.animation``), then ``metrics.json`` last:
    its presence marks a finished run.

    A replicated run also writes ``replicates.parquet`` (one row per replicate: its seeds and
    every metric); its time series is replicate 0's, or every replicate's with a
    ``replicate`` column when ``output.all_replicates`` is set.
    """
    result = outcome.result
    if outcome.replicate_metrics:
        import pandas as pd  # here: a sweep's processes start 0.3 s sooner without it

        write_parquet(run_dir / "replicates.parquet", pd.DataFrame(outcome.replicate_metrics))
    if cfg.output.timeseries:
        if outcome.replicates and cfg.output.all_replicates:
            import pyarrow as pa

            table = pa.concat_tables(
                [r.to_arrow(replicate=i) for i, r in enumerate(outcome.replicates)]
            )
        else:
            table = result.to_arrow()
        write_parquet(run_dir / "timeseries.parquet", table, dictionary=False)
    figures = cfg.output.figures if cfg.output.figures is not None else not multirun
    if figures and result.time.size > 1:
        import matplotlib.pyplot as plt

        from prr_experiments.plotting import FIGURES

        for name, make in FIGURES.items():
            figure = make(result)
            write_figure(run_dir / name, figure)
            plt.close(figure)
    if cfg.output.animation and result.time.size > 1:
        from prr_experiments.reports.animation import write_animation

        write_animation(outcome.built.robot, result, run_dir)
    write_json(run_dir / "metrics.json", outcome.metrics)


def _remove_failed_run_dir(run_dir: Path) -> None:
    """Remove a run directory that holds only Hydra's own files (config, log)."""
    if not run_dir.is_dir():
        return
    leftovers = [p for p in run_dir.iterdir() if p.name != ".hydra" and p.suffix != ".log"]
    if not leftovers:
        shutil.rmtree(run_dir, ignore_errors=True)


def _invalid_config(error: ConfigError, run_dir: Path, multirun: bool) -> dict:
    """A config error: exit status 2 for a single run; a sweep's job records it and ends."""
    if not multirun:
        print(f"prr-run: error: {error}", file=sys.stderr)
        _remove_failed_run_dir(run_dir)
        sys.exit(2)
    metrics = {"status": "invalid_config", "reason": str(error)}
    write_json(run_dir / "metrics.json", metrics)
    print(f"prr-run: job {run_dir.name}: invalid config: {error}", file=sys.stderr)
    return metrics


def _run_and_write(cfg: DictConfig, run_dir: Path, multirun: bool) -> dict | None:
    """Run, write outputs, print the summary; return what ``metrics.json`` now holds (None
    if it could not be written: the job is unfinished)."""
    try:
        if cfg.objective not in objective_names():
            raise ConfigError(
                f"objective = {cfg.objective!r} is not allowed; allowed: {objective_names()}"
            )
        outcome = run_experiment(cfg)
    except ConfigError as error:
        return _invalid_config(error, run_dir, multirun)
    except Exception as error:  # noqa: BLE001 - a sweep must never lose its other runs
        if isinstance(error.__cause__, KeyboardInterrupt):
            # Ctrl-C inside a compiled call arrives as a SystemError caused by it: the job was
            # interrupted, not failed (no metrics.json: resume reruns it).
            raise error.__cause__ from None
        # A Ctrl-C recorded during the job that surfaced as some other error (one landing in
        # the return of a compiled call outside the loop, first_bad_pose's, was a SystemError
        # without it as its cause, and the job "failed"): interrupted too.
        raise_if_interrupted()
        if not multirun:
            raise
        metrics = {"status": "failed", "reason": repr(error)}
        write_json(run_dir / "metrics.json", metrics)
        print(f"prr-run: job {run_dir.name}: failed: {error!r}", file=sys.stderr)
        return metrics
    try:
        write_run_outputs(run_dir, outcome, cfg, multirun)
    except OSError as error:
        if not multirun:
            raise
        # No metrics.json: the job is unfinished, and resume=true runs it again.
        print(
            f"prr-run: job {run_dir.name}: cannot write {error.filename}: {error.strerror}; "
            "not finished",
            file=sys.stderr,
        )
        return None
    metrics = outcome.metrics
    label = f"{metrics['controller']} on trajectory {cfg.trajectory.name}, "
    label += f"{cfg.sim.control_rate / 1e3:g} kHz, payload {cfg.payload.mass:g} kg, "
    label += f"estimator {metrics['estimator']}"
    if metrics["oracle"]:
        label += " (ORACLE: uses the true parameters, simulation only)"
    status = metrics["status"]
    print(f"prr-run: {label}: {status}" + (f" ({metrics['reason']})" if metrics["reason"] else ""))
    if not multirun:
        print(summary_table(metrics))
        print(f"outputs: {run_dir}")
    return metrics


def run_job(cfg: DictConfig, run_dir: Path, multirun: bool, sweep_dir: Path | None = None) -> float:
    """One job: run, write outputs, print the summary, log it to the tracker
    (``tracking``; the sweep's parent run is in ``sweep_dir``); return the sweep objective."""
    finished = run_dir / "metrics.json"
    metrics = finished_metrics(finished) if multirun and cfg.resume else None
    if metrics is not None:
        print(f"prr-run: job {run_dir.name}: finished before ({metrics.get('status')}), skipped")
        return objective_value(metrics, cfg.objective)
    started = time.time()
    try:
        tracking = build_tracking(cfg.tracking)
    except ConfigError as error:
        _invalid_config(error, run_dir, multirun)
        return math.inf
    metrics = _run_and_write(cfg, run_dir, multirun)
    if metrics is None:
        return math.inf
    if tracking is not None:
        track_run(tracking, cfg, run_dir, metrics, started, sweep_dir)
    if metrics["status"] != "completed":
        return math.inf
    return float(metrics[cfg.objective])


@hydra.main(version_base="1.3", config_path="pkg://prr_experiments.conf", config_name="config")
def hydra_main(cfg: DictConfig) -> float:
    """The Hydra task of ``prr-run``: one job of the composed config."""
    hydra_cfg = HydraConfig.get()
    OmegaConf.set_readonly(cfg, True)
    multirun = hydra_cfg.mode == RunMode.MULTIRUN
    sweep_dir = Path(hydra_cfg.sweep.dir) if multirun else None
    with interruptible():  # a joblib worker's own process installs it here
        objective = run_job(cfg, Path(hydra_cfg.runtime.output_dir), multirun, sweep_dir)
    if multirun:
        freeze_after_first_job()
    return objective


#: Whether this process froze its objects already (:func:`freeze_after_first_job`). A flag,
#: not ``gc.get_freeze_count()``: that walks every frozen object, 15 ms a call once the core
#: is loaded (about 210,000 objects), a third of a paper job's whole cost beyond its physics.
_frozen_after_first_job = False


def freeze_after_first_job() -> None:
    """Once per process, after its first job of a sweep: ``gc.freeze()``. That job loaded the
    compiled core (numba's dispatchers and types: hundreds of thousands of objects that live
    as long as the process); frozen, every later full collection skips them. Unfrozen, one
    such collection every 20-odd jobs of a serial paper sweep took about 110 ms (about 4 ms a
    job). Whatever cyclic garbage the first job left stays too (a few objects)."""
    global _frozen_after_first_job
    if not _frozen_after_first_job:
        gc.freeze()
        _frozen_after_first_job = True


#: Exit statuses: bad input; outputs that cannot be written; interrupted (128 + SIGINT).
EXIT_BAD_INPUT = 2
EXIT_CANNOT_WRITE = 1
EXIT_INTERRUPTED = 130
INTERRUPTED = (
    "prr-run: interrupted; finished runs are kept (each has its metrics.json, written last). "
    "A sweep continues with the same command and hydra.sweep.dir=<its directory, printed at "
    "its start> resume=true"
)


def _fail(message: str, status: int = EXIT_BAD_INPUT) -> None:
    print(f"prr-run: error: {message}", file=sys.stderr)
    sys.exit(status)


def main() -> None:
    """Entry point of ``prr-run`` (see ``prr-run --help``)."""
    from hydra._internal.utils import get_args_parser

    arguments, _ = get_args_parser().parse_known_args(sys.argv[1:])
    try:
        problem = check_overrides(list(arguments.overrides))
    except COMPOSITION_ERRORS as error:
        problem = explain(error)
    if problem:
        _fail(problem)
    # Hydra prints composition errors itself and exits 1 unless HYDRA_FULL_ERROR is set; with
    # it set they reach this function, which words them like every other bad input.
    previous = os.environ.get("HYDRA_FULL_ERROR")
    os.environ["HYDRA_FULL_ERROR"] = "1"
    try:
        with interruptible():
            hydra_main()
    except COMPOSITION_ERRORS as error:
        _fail(explain(error))
    except OSError as error:
        if error.filename is None:
            raise
        _fail(f"cannot write {error.filename}: {error.strerror}", EXIT_CANNOT_WRITE)
    except KeyboardInterrupt:
        print(INTERRUPTED, file=sys.stderr)
        sys.exit(EXIT_INTERRUPTED)
    finally:
        if previous is None:
            os.environ.pop("HYDRA_FULL_ERROR", None)
        else:
            os.environ["HYDRA_FULL_ERROR"] = previous


if __name__ == "__main__":
    main()
