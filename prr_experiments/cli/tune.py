"""``prr-tune``: tune a controller's gains with Optuna, for the smallest pose error under a
torque limit; the fair "each controller at its best" comparison.

    prr-tune --controller as --trials 60 [--torque-limit 30] [--storage sqlite:///outputs/tune.db]
             [--report reports/sync-benefit] [--slurm-workers N] [override ...]

The study lives in SQLite storage (``--storage``), so rerunning the same command resumes it
with more trials. Each trial composes the same config as ``prr-run`` (``controller=<name>`` plus
the given overrides and the sampled gains) and runs it through
:func:`prr_experiments.experiment.run_experiment`. Trials whose peak motor torque exceeds the
limit are infeasible (Optuna constraints), failed runs are penalized. The gains are sampled
within 90 % of the sampled-data stability limit of the conditions' control rate
(:func:`prr_experiments.search_spaces.suggest_gains`), so no trial is spent on gains that
diverge under the zero-order hold. With ``--report``, the
best result is recorded in ``<report>/tuned.json`` and shown by ``prr-report``.

With ``--slurm-workers N`` the trials run as N SLURM jobs (workers) that share the study's
storage, each proposing and running trials until its share is done; the command waits for
them and prints the best as usual (docs/cluster.md says why workers rather than one job per
trial).
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

import optuna

from prr_experiments.control.sampled_limit import lightest_joint_mass
from prr_experiments.experiment import build_experiment, load_config, run_experiment
from prr_experiments.io import write_json
from prr_experiments.search_spaces import SEARCH_SPACES, suggest_gains
from prr_experiments.tuning.sampling import reseed

PENALTY = 1e6


def sampled_data_bound(controller: str, overrides: list[str]) -> tuple[float, float]:
    """The control period (s) and the lightest joint-space mass along the reference (kg) of
    the tuned conditions: what :func:`~prr_experiments.search_spaces.suggest_gains` caps the
    gains with (the limit of ``docs/controllers.md``)."""
    built = build_experiment(load_config([f"controller={controller}", *overrides]))
    references = built.setup.reference_array
    poses = references[:: max(1, len(references) // 200)]
    return 1.0 / built.settings.control_rate, lightest_joint_mass(built.robot, poses)


def gain_overrides(controller: str, trial: optuna.Trial, bound=(None, None)) -> list[str]:
    gains = suggest_gains(
        controller, lambda name, low, high: trial.suggest_float(name, low, high, log=True), *bound
    )
    return [f"controller.{name}={value!r}" for name, value in gains.items()]


def make_objective(controller: str, overrides: list[str], objective: str, torque_limit: float):
    bound = sampled_data_bound(controller, overrides)

    def evaluate(trial: optuna.Trial) -> float:
        config = load_config(
            [f"controller={controller}", *overrides, *gain_overrides(controller, trial, bound)]
        )
        outcome = run_experiment(config)
        metrics = outcome.metrics
        trial.set_user_attr("status", metrics["status"])
        if metrics["status"] != "completed":
            trial.set_user_attr("reason", metrics["reason"])
            trial.set_user_attr("torque_excess_Nm", PENALTY)
            trial.set_constraint("torque_excess_Nm", PENALTY)
            return PENALTY
        excess = metrics["torque_max_Nm"] - torque_limit
        trial.set_user_attr("torque_excess_Nm", excess)
        # Feasible when <= 0 (Optuna's constraint convention).
        trial.set_constraint("torque_excess_Nm", excess)
        for key in ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg", "torque_max_Nm"):
            trial.set_user_attr(key, metrics[key])
        return float(metrics[objective])

    return evaluate


def open_study(
    controller: str,
    storage: str,
    study_name: str | None = None,
    overrides: list[str] | None = None,
    objective: str = "position_err_rms_mm",
    torque_limit: float = math.inf,
    seed: int = 0,
) -> optuna.Study:
    """Create (or load) the study, with the default gains queued as its first trial."""
    if controller not in SEARCH_SPACES:
        raise ValueError(
            f"controller = {controller!r} is not allowed; allowed: {list(SEARCH_SPACES)}"
        )
    overrides = list(overrides or [])
    name = study_name or f"{controller}-{objective}-{torque_limit:g}Nm-" + "-".join(overrides)
    study = optuna.create_study(
        study_name=name, storage=storage, direction="minimize", load_if_exists=True
    )
    # A resumed study must draw new points, not repeat the first session's.
    reseed(study, seed)
    study.set_user_attr("controller", controller)
    study.set_user_attr("overrides", overrides)
    study.set_user_attr("objective", objective)
    study.set_user_attr("torque_limit_Nm", torque_limit)
    if not any(t.state == optuna.trial.TrialState.COMPLETE for t in study.trials):
        # Start from the documented defaults, so the best can only improve on them.
        defaults = load_config([f"controller={controller}"]).controller
        study.enqueue_trial({key: float(defaults[key]) for key in SEARCH_SPACES[controller]})
    return study


def tune(
    controller: str,
    trials: int,
    storage: str,
    study_name: str | None = None,
    overrides: list[str] | None = None,
    objective: str = "position_err_rms_mm",
    torque_limit: float = math.inf,
    seed: int = 0,
    progress_bar: bool = False,
) -> optuna.Study:
    """Run (or resume) the study and return it; ``progress_bar`` shows Optuna's bar (trials
    done, time elapsed and left) on stderr."""
    study = open_study(controller, storage, study_name, overrides, objective, torque_limit, seed)
    study.optimize(
        make_objective(controller, list(overrides or []), objective, torque_limit),
        n_trials=trials,
        show_progress_bar=progress_bar,
    )
    return study


def run_worker(study_name: str, storage: str, trials: int, seed: int) -> int:
    """One worker of a study that several processes share through its storage.

    Parameters
    ----------
    study_name, storage : str
        The study :func:`open_study` created.
    trials : int
        Trials this worker runs.
    seed : int
        The worker's own sampler seed (workers with one seed would propose the same gains).

    Returns
    -------
    int
        The number of trials in the study when this worker finished.
    """
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    study = optuna.load_study(
        study_name=study_name, storage=storage, sampler=optuna.samplers.TPESampler(seed=seed)
    )
    attrs = study.user_attrs
    study.optimize(
        make_objective(
            attrs["controller"], attrs["overrides"], attrs["objective"], attrs["torque_limit_Nm"]
        ),
        n_trials=trials,
    )
    return len(study.trials)


def split_trials(trials: int, workers: int) -> list[int]:
    """``trials`` shared among at most ``workers`` workers, the first ones taking one more."""
    workers = min(workers, trials)
    return [trials // workers + (i < trials % workers) for i in range(workers)]


def tune_on_slurm(
    study: optuna.Study,
    storage: str,
    trials: int,
    workers: int,
    folder: Path,
    seed: int = 0,
    partition: str | None = None,
    timeout_min: int = 60,
    poll_s: float = 10.0,
) -> list[str]:
    """Run ``trials`` more trials of ``study`` as ``workers`` SLURM jobs sharing ``storage``.

    Each job is a :func:`run_worker` (one core, 2 GB) with its own seed; the study's storage
    must be reachable from every node (SQLite on a shared filesystem for a few workers, an
    RDB server for many). Returns the ids of the workers' jobs.

    Raises
    ------
    RuntimeError
        If a worker ended without finishing its trials (its SLURM state and log).
    """
    import submitit

    from prr_experiments.cli.slurm_queue import HAS_RESULT, wait_for_jobs

    executor = submitit.AutoExecutor(folder=str(Path(folder) / "%j"), cluster="slurm")
    executor.update_parameters(
        name="prr-tune",
        timeout_min=timeout_min,
        cpus_per_task=1,
        mem_gb=2,
        slurm_partition=partition,
        slurm_array_parallelism=workers,
    )
    shares = split_trials(trials, workers)
    jobs = executor.map_array(
        run_worker,
        [study.study_name] * len(shares),
        [storage] * len(shares),
        shares,
        [seed + 1 + worker for worker in range(len(shares))],
    )
    print(f"prr-tune: {len(jobs)} SLURM workers ({jobs[0].job_id.split('_')[0]}), {shares} trials")
    states = wait_for_jobs(jobs, poll_s, result_wait_s=15.0)
    lost = [
        f"{job.job_id} ended {states[job.job_id]} (log: {job.paths.stderr})"
        for job in jobs
        if states[job.job_id] != HAS_RESULT
    ]
    if lost:
        raise RuntimeError("SLURM workers failed: " + "; ".join(lost))
    for job in jobs:
        job.results()  # raises a worker's own exception
    return [job.job_id for job in jobs]


def best_feasible(study: optuna.Study) -> optuna.trial.FrozenTrial | None:
    feasible = [
        t
        for t in study.trials
        if t.state == optuna.trial.TrialState.COMPLETE
        and t.user_attrs.get("torque_excess_Nm", 1) <= 0
    ]
    return min(feasible, key=lambda t: t.value) if feasible else None


def record(report_dir: Path, study: optuna.Study, best: optuna.trial.FrozenTrial) -> Path:
    """Add this controller's best to ``<report_dir>/tuned.json``."""
    path = Path(report_dir) / "tuned.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    controller = study.user_attrs["controller"]
    data[controller] = {
        "study": study.study_name,
        "trials": len(study.trials),
        "objective": study.user_attrs["objective"],
        "value": best.value,
        "torque_limit_Nm": study.user_attrs["torque_limit_Nm"],
        "overrides": study.user_attrs["overrides"],
        "gains": best.params,
        "metrics": {k: v for k, v in best.user_attrs.items() if k != "torque_excess_Nm"},
    }
    return write_json(path, data)


def main(argv: list[str] | None = None) -> None:
    # The whole docstring as written (its first sentence spans two lines), less its markup.
    description = re.sub(r":func:`([^`]+)`", r"\1", __doc__).replace("``", "")
    parser = argparse.ArgumentParser(
        prog="prr-tune",
        description=description,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--controller", required=True, choices=sorted(SEARCH_SPACES))
    parser.add_argument("--trials", type=int, default=40)
    parser.add_argument("--storage", default="sqlite:///outputs/tune.db")
    parser.add_argument("--study", default=None, help="study name (default: from the settings)")
    parser.add_argument("--objective", default="position_err_rms_mm")
    parser.add_argument("--torque-limit", type=float, default=math.inf, help="N*m")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--report", type=Path, default=None, help="report folder for tuned.json")
    parser.add_argument(
        "--slurm-workers",
        type=int,
        default=0,
        help="run the trials as this many SLURM jobs sharing --storage (default 0: here)",
    )
    parser.add_argument("--slurm-partition", default=None, help="SLURM partition of the workers")
    parser.add_argument("--slurm-timeout-min", type=int, default=60, help="per worker")
    parser.add_argument("--slurm-poll-s", type=float, default=10.0, help="squeue poll period")
    parser.add_argument("overrides", nargs="*", help="prr-run overrides, e.g. payload=one_kg")
    # Imported here: the multi-condition mode's modules import this one's PENALTY.
    from prr_experiments.cli import tune_conditions

    tune_conditions.add_arguments(parser)
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error(f"--trials = {args.trials} is not allowed: at least 1")
    if args.storage.startswith("sqlite:///"):
        Path(args.storage.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
    if args.slurm_workers < 0:
        parser.error(f"--slurm-workers = {args.slurm_workers} is not allowed: 0 or more")
    if args.slurm_workers and args.storage.startswith("sqlite:///:memory:"):
        parser.error("--storage = sqlite:///:memory: is not allowed with --slurm-workers")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if tune_conditions.wanted(args):
        if args.slurm_workers:
            parser.error("--slurm-workers is not allowed with --experiment or --condition")
        tune_conditions.run(args, parser)
        return
    settings = (args.study, args.overrides, args.objective, args.torque_limit, args.seed)
    if args.slurm_workers:
        study = open_study(args.controller, args.storage, *settings)
        tune_on_slurm(
            study,
            args.storage,
            args.trials,
            args.slurm_workers,
            Path(args.storage.removeprefix("sqlite:///")).parent / "prr-tune-slurm"
            if args.storage.startswith("sqlite:///")
            else Path("outputs") / "prr-tune-slurm",
            args.seed,
            args.slurm_partition,
            args.slurm_timeout_min,
            args.slurm_poll_s,
        )
        study = optuna.load_study(study_name=study.study_name, storage=args.storage)
    else:
        study = tune(args.controller, args.trials, args.storage, *settings, progress_bar=True)
    best = best_feasible(study)
    if best is None:
        raise SystemExit(
            f"prr-tune: no feasible trial in {len(study.trials)} "
            f"(torque limit {args.torque_limit} N*m)"
        )
    print(f"prr-tune: study {study.study_name!r}, {len(study.trials)} trials")
    print(
        f"best {args.objective} = {best.value:.6g} with "
        + ", ".join(f"{k}={v:.6g}" for k, v in best.params.items())
    )
    print(
        "rerun it: prr-run controller="
        + args.controller
        + " "
        + " ".join([*args.overrides, *(f"controller.{k}={v!r}" for k, v in best.params.items())])
    )
    if args.report is not None:
        print(f"recorded in {record(args.report, study, best)}")


if __name__ == "__main__":
    main()
