"""What a run costs outside the compiled core: a new process, Hydra, a sweep's jobs, a study.

* ``first_run_*``: the first paper run of a new process, with compilation (empty numba cache)
  and from the on-disk cache (child processes, since this one has compiled already).
* ``first_compile_s``: issue 23's name for ``first_run_compile_s`` (the same measurement).
* ``tune_trial_*``: ``prr-tune`` trials of A-S on ``robustness_train`` (8 conditions x 5
  robots, SQLite storage) in a child process: a trial's wall time, its simulations' time and
  ``tune_trial_overhead_fraction``, the share of the trial that is not simulation
  (:mod:`prr_experiments.tuning.overhead`; Optuna's storage writes included).
* ``hydra_compose_ms``: one composition of the ``prr-run`` config through Hydra's compose API
  (``load_config``), in this process: what Hydra's own launchers paid twice per job.
* ``sweep_job_*``: per job of a serial value sweep (the basic launcher, 61 ``payload.mass``
  values): ``sweep_job_ms`` is the median time from one job's ``metrics.json`` (written last)
  to the next one's, the whole cycle of a job (its log line, config, ``.hydra`` files,
  logging, setup, simulation, metrics, outputs, callbacks), its simulation (the compiled loop)
  timed here; ``sweep_job_total_overhead_ms`` is the difference: everything a job costs beyond
  its physics. The process start, the imports, the first job's loading of the core and the
  end-of-sweep report are not a job's (the 1,000-job sweep below includes them). Measured
  before as ``(wall(21 jobs) - wall(1 job)) / 20`` (kept as ``sweep_job_difference_ms``):
  that also divided among the jobs what a sweep of 21 costs once and a sweep of one does not
  (mostly its end-of-sweep report: 1.8 s for 21 jobs, 1.1 s for one, on 2026-12-22), 10-20
  ms a job more than the jobs' own cycle, by how much depending on N.
  ``sweep_job_overhead_ms`` and ``sweep_job_overhead_beyond_hydra_ms`` subtract one and two
  ``hydra_compose_ms``, as issue 14 judged it when Hydra composed every job twice (with
  prr-run's sweeper they go negative: a job is no composition).
* ``sweep_*``: ``--sweep-runs`` paper variants (payload x control rate) through joblib on 2
  cores, wall time; ``sweep_1000_*``: a 1,000-job value sweep of the paper run
  (``controller.K_r``), joblib on 2 cores, its end-of-sweep report included.
* the study: a ``prr-run --multirun`` grid on every core (the joblib launcher, one job per
  core; or one job at a time with its replicates on numba's threads, ``sim.threads``), its
  simulated control periods (samples x replicates of every run, from ``metrics.json``) per
  wall second, that rate over the ideal ``cores / control_period_effects`` (the cores doing
  nothing but control periods with every effect on), and ``study_start_s``: its wall time
  before the first job starts (the first job's ``.hydra/config.yaml`` is written).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from itertools import pairwise
from pathlib import Path

from prr_experiments.bench.timing import best_time

#: The study grid: the held-out robustness grid (conf/experiment/robustness.yaml: 24
#: conditions x 16 arms x 50 robots).
STUDY = ["experiment=robustness"]
#: Joblib on 2 cores, as the targets were set for.
JOBLIB_2 = ["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"]
#: The sweepers prr-bench can time: prr-run's (the default), or Hydra's basic sweeper with
#: Hydra's own launchers and run_job (the "before" of issue 23, in the same conditions).
SWEEPERS = ("prr", "basic")

FIRST_RUN = (
    "import time; t0 = time.perf_counter(); "
    "from prr_experiments.experiment import load_config, run_experiment; "
    "t1 = time.perf_counter(); run_experiment(load_config(['output.figures=false'])); "
    "t2 = time.perf_counter(); print(t1 - t0, t2 - t1)"
)


def _prr_run() -> str:
    return str(Path(sys.executable).parent / "prr-run")


def _multirun(
    overrides: list[str], folder: Path, launcher: list[str], sweeper: str = "prr"
) -> float:
    """Wall time (s) of ``prr-run --multirun`` with ``sweeper`` (one of :data:`SWEEPERS`)
    into ``folder``, from a child process."""
    if sweeper not in SWEEPERS:
        raise ValueError(f"sweeper = {sweeper!r} is not allowed; allowed: {', '.join(SWEEPERS)}")
    command = [
        _prr_run(),
        "--multirun",
        f"hydra/sweeper={sweeper}",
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


def bench_first_run() -> dict:
    """First paper run in a new process: empty numba cache, then the on-disk cache."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        for label in ("compile", "cached"):
            environment = dict(os.environ, NUMBA_CACHE_DIR=cache)
            process = subprocess.run(
                [sys.executable, "-c", FIRST_RUN],
                capture_output=True,
                text=True,
                env=environment,
                check=True,
            )
            imports, first = (float(value) for value in process.stdout.split()[-2:])
            out[f"first_run_{label}_s"] = first
            out[f"first_run_{label}_import_s"] = imports
    out["first_compile_s"] = out["first_run_compile_s"]
    return out


#: Times tuning trials in a child process (``prr_experiments.tuning`` is not bench's to import).
TUNE = (
    "import json; from prr_experiments.tuning.overhead import trial_overhead; "
    "r = trial_overhead(trials={trials}); "
    "print(json.dumps([sum(r.trial_s), sum(r.simulation_s), r.fraction]))"
)


def bench_tune(trials: int = 10) -> dict:
    """``trials`` timed ``prr-tune`` trials (after an untimed first one, which loads the core)."""
    process = subprocess.run(
        [sys.executable, "-c", TUNE.format(trials=trials)],
        capture_output=True,
        text=True,
        check=True,
    )
    trial_s, simulation_s, fraction = json.loads(process.stdout.splitlines()[-1])
    return {
        "tune_trials": trials,
        "tune_trial_ms": trial_s / trials * 1e3,
        "tune_trial_simulation_ms": simulation_s / trials * 1e3,
        "tune_trial_overhead_fraction": fraction,
    }


def bench_compose(repeat: int = 10) -> dict:
    from prr_experiments.experiment import load_config

    load_config(["payload.mass=0.1"])
    times = []
    for k in range(repeat):
        start = time.perf_counter()
        load_config([f"payload.mass={0.1 + 0.01 * k:g}", "output.figures=false"])
        times.append(time.perf_counter() - start)
    return {"hydra_compose_ms": min(times) * 1e3}


def job_cycle_s(folder: Path) -> float:
    """The median time (s) from one job's ``metrics.json`` to the next one's in the serial
    sweep ``folder`` (its job directories named by job number; the first job, which loads the
    core, has no predecessor and is left out)."""
    jobs = sorted((p for p in folder.iterdir() if p.name.isdigit()), key=lambda p: int(p.name))
    finished = [(job / "metrics.json").stat().st_mtime for job in jobs]
    if len(finished) < 3:
        raise ValueError(f"{folder} holds {len(finished)} finished jobs; a cycle needs 3")
    return statistics.median(b - a for a, b in pairwise(finished))


def bench_job_overhead(compose_ms: float, jobs: int = 61, sweeper: str = "prr") -> dict:
    """Per-job cost of a serial value sweep of paper runs, and its parts (module docstring)."""
    from prr_experiments.experiment import build_experiment, load_config
    from prr_experiments.sim.simulate import execute

    masses = ",".join(f"{0.05 * k:g}" for k in range(jobs))
    few = ",".join(f"{0.05 * k:g}" for k in range(21))
    # The least of two tries of each: one slow try (another process on the machine) would
    # otherwise move the figures by milliseconds a job.
    cycles = []
    with tempfile.TemporaryDirectory() as root:
        for t in range(2):
            folder = Path(root, f"many{t}")
            _multirun([f"payload.mass={masses}"], folder, [], sweeper)
            cycles.append(job_cycle_s(folder))
        one = min(
            _multirun(["payload.mass=0"], Path(root, f"one{t}"), [], sweeper) for t in range(2)
        )
        twenty_one = min(
            _multirun([f"payload.mass={few}"], Path(root, f"few{t}"), [], sweeper) for t in range(2)
        )
    per_job = min(cycles)
    setup = build_experiment(load_config(["output.figures=false"])).setup
    execute(setup)
    simulation = best_time(lambda: execute(setup))
    total = per_job * 1e3 - simulation * 1e3
    return {
        "sweep_job_ms": per_job * 1e3,
        "sweep_job_difference_ms": (twenty_one - one) / 20 * 1e3,
        "sweep_job_simulation_ms": simulation * 1e3,
        "sweep_job_total_overhead_ms": total,
        "sweep_job_overhead_ms": total - compose_ms,
        "sweep_job_overhead_beyond_hydra_ms": total - 2 * compose_ms,
    }


def bench_sweep(runs: int, paper_numpy_ms: float, sweeper: str = "prr") -> dict:
    """``runs`` paper variants via ``prr-run --multirun`` with joblib on 2 cores."""
    payloads = max(1, runs // 10)
    rates = runs // payloads
    masses = ",".join(f"{0.1 * k:g}" for k in range(payloads))
    control_rates = ",".join(str(10_000 + 100 * k) for k in range(rates))
    with tempfile.TemporaryDirectory() as folder:
        sweep = Path(folder, "sweep")
        grid = [f"payload.mass={masses}", f"sim.control_rate={control_rates}"]
        wall = _multirun(grid, sweep, JOBLIB_2, sweeper)
        done = len(list(sweep.glob("*/metrics.json")))
    return {
        "sweep_runs": done,
        "sweep_wall_s": wall,
        "sweep_per_run_s": wall / max(done, 1),
        "sweep_numpy_estimate_s": done * paper_numpy_ms / 1e3 / 2,
    }


def bench_sweep_1000(runs: int = 1000, sweeper: str = "prr") -> dict:
    """A value sweep of ``runs`` paper runs (``controller.K_r`` from 10 in steps of 0.05
    N s/m) through joblib on 2 cores, with its end-of-sweep report, wall time."""
    gains = ",".join(f"{10 + 0.05 * k:.2f}" for k in range(runs))
    with tempfile.TemporaryDirectory() as folder:
        sweep = Path(folder, "sweep")
        report = [f"report.out_root={folder}/reports", "report.name=bench"]
        wall = _multirun([f"controller.K_r={gains}", *report], sweep, JOBLIB_2, sweeper)
        done = len(list(sweep.glob("*/metrics.json")))
        if not Path(folder, "reports", "bench", "report.md").is_file():
            raise RuntimeError(f"the {runs}-run sweep wrote no report")
    return {"sweep_1000_runs": done, "sweep_1000_s": wall}


def bench_study(
    control_period_effects_us: float,
    overrides: list[str] | None = None,
    keep: Path | None = None,
    launcher: str = "joblib",
    sweeper: str = "prr",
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
        started = time.time()
        wall = _multirun(overrides, folder, arguments, sweeper)
        first_job = min(path.stat().st_ctime for path in folder.glob("*/.hydra/config.yaml"))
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
        "study_start_s": first_job - started,
        "study_periods_per_s": periods / wall,
        "study_efficiency": periods / wall / ideal,
    }
