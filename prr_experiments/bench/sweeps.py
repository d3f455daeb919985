"""What a sweep costs beyond its simulations: Hydra's composition, each job's own overhead,
and the wall time and efficiency of a whole study on this machine's cores.

* ``hydra_compose_ms``: one composition of the ``prr-run`` config with a job's overrides
  through Hydra's compose API (what a launcher does once per job), in this process.
* ``sweep_job_overhead_ms``: per job of a serial in-process sweep (Hydra's basic launcher),
  ``(wall(N jobs) - wall(1 job)) / (N - 1)`` (so the process start and the imports cancel),
  minus the composition and minus the job's simulation time (the compiled loop): what is left
  is Hydra's second composition of each job (its sweeper composes every job once up front to
  validate the batch, ``Sweeper.validate_batch_is_legal``), the ``.hydra`` files, logging, our
  setup, parquet, metrics and callbacks; ``sweep_job_overhead_beyond_hydra_ms`` subtracts that
  second composition too.
* the study: a ``prr-run --multirun`` grid on every core (the joblib launcher, one job per
  core; or one job at a time with its replicates on numba's threads, ``sim.threads``), its
  simulated control periods (samples x replicates of every run, from ``metrics.json``) per
  wall second, and that rate over the ideal ``cores / control_period_effects`` (the cores
  doing nothing but control periods with every effect on).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from prr_experiments.bench.timing import best_time

#: The study grid: the held-out robustness grid (conf/experiment/robustness.yaml: 24
#: conditions x 8 arms x 20 replicates).
STUDY = ["experiment=robustness"]


def _prr_run() -> str:
    return str(Path(sys.executable).parent / "prr-run")


def _multirun(overrides: list[str], folder: Path, launcher: list[str]) -> float:
    command = [
        _prr_run(),
        "--multirun",
        *launcher,
        *overrides,
        "output.figures=false",
        f"hydra.sweep.dir={folder}",
    ]
    start = time.perf_counter()
    subprocess.run(command, capture_output=True, text=True, check=True, cwd=folder.parent)
    return time.perf_counter() - start


def _simulated_periods(folder: Path) -> tuple[int, int, int, int]:
    """(runs, completed runs, simulations, simulated control periods) of a finished sweep
    folder (a replicated run counts each replicate)."""
    runs = completed = simulations = periods = 0
    for path in folder.glob("*/metrics.json"):
        metrics = json.loads(path.read_text())
        runs += 1
        if metrics.get("status") == "completed":
            completed += 1
        replicates = int(metrics.get("replicates", 1))
        simulations += replicates
        periods += int(metrics.get("samples", 0)) * replicates
    return runs, completed, simulations, periods


def bench_compose(repeat: int = 10) -> dict:
    from prr_experiments.experiment import load_config

    load_config(["payload.mass=0.1"])
    times = []
    for k in range(repeat):
        start = time.perf_counter()
        load_config([f"payload.mass={0.1 + 0.01 * k:g}", "output.figures=false"])
        times.append(time.perf_counter() - start)
    return {"hydra_compose_ms": min(times) * 1e3}


def bench_job_overhead(compose_ms: float, jobs: int = 21) -> dict:
    """Per-job overhead of a serial sweep of paper runs (module docstring)."""
    from prr_experiments.experiment import build_experiment, load_config
    from prr_experiments.sim.simulate import execute

    masses = ",".join(f"{0.05 * k:g}" for k in range(jobs))
    # The least of two tries of each: one slow try (another process on the machine) would
    # otherwise move the difference by tens of milliseconds a job.
    with tempfile.TemporaryDirectory() as root:
        one = min(_multirun(["payload.mass=0"], Path(root, f"one{t}"), []) for t in range(2))
        many = min(
            _multirun([f"payload.mass={masses}"], Path(root, f"many{t}"), []) for t in range(2)
        )
    per_job = (many - one) / (jobs - 1)
    setup = build_experiment(load_config(["output.figures=false"])).setup
    execute(setup)
    simulation = best_time(lambda: execute(setup))
    overhead = per_job * 1e3 - compose_ms - simulation * 1e3
    return {
        "sweep_job_ms": per_job * 1e3,
        "sweep_job_simulation_ms": simulation * 1e3,
        "sweep_job_overhead_ms": overhead,
        # Hydra's sweeper composes every job once more before launching any
        # (Sweeper.validate_batch_is_legal), a second compose per job that is Hydra's own.
        "sweep_job_overhead_beyond_hydra_ms": overhead - compose_ms,
    }


def bench_study(
    control_period_effects_us: float,
    overrides: list[str] | None = None,
    keep: Path | None = None,
    launcher: str = "joblib",
) -> dict:
    """Wall time and efficiency of a study grid on every core; ``keep``: the sweep directory
    to leave the study in (else a temporary one). ``launcher``: ``joblib`` runs one job per
    core, each replicate after the other; ``threads`` runs one job at a time (Hydra's basic
    launcher) with its replicates spread over the cores (``sim.threads``)."""
    cores = os.cpu_count() or 1
    overrides = STUDY if overrides is None else overrides
    if launcher == "joblib":
        arguments = ["hydra/launcher=joblib", f"hydra.launcher.n_jobs={cores}"]
    elif launcher == "threads":
        arguments = [f"sim.threads={cores}"]
    else:
        raise ValueError(f"launcher = {launcher!r} is not allowed; allowed: joblib, threads")
    with tempfile.TemporaryDirectory() as root:
        folder = Path(keep).resolve() if keep is not None else Path(root, "study")
        folder.parent.mkdir(parents=True, exist_ok=True)
        wall = _multirun(overrides, folder, arguments)
        runs, completed, simulations, periods = _simulated_periods(folder)
    ideal = cores / (control_period_effects_us * 1e-6)
    return {
        "study_grid": " ".join(overrides),
        "study_launcher": launcher,
        "study_runs": runs,
        "study_completed": completed,
        "study_simulations": simulations,
        "study_periods": periods,
        "study_s": wall,
        "study_periods_per_s": periods / wall,
        "study_efficiency": periods / wall / ideal,
    }
