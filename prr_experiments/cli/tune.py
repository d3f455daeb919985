"""``prr-tune``: tune a controller's gains with Optuna, for the smallest pose error under a
torque limit; the fair "each controller at its best" comparison.

    prr-tune --controller as --trials 60 [--torque-limit 30] [--storage sqlite:///outputs/tune.db]
             [--report reports/sync-benefit] [--slurm-workers N] [override ...]

The study lives in SQLite storage (``--storage``), so rerunning the same command resumes it
with more trials. The conditions are composed once, as ``prr-run`` composes them
(``controller=<name>`` plus the given overrides); each trial sets its sampled gains on a copy
and runs it as :func:`prr_experiments.experiment.run_experiment` does. Trials whose peak motor
torque exceeds the limit are infeasible (Optuna constraints), failed runs are penalized. The
gains are sampled within 90 % of the sampled-data stability limit of every condition
(:func:`prr_experiments.tuning.sampled_cap.suggest_gains`), so no trial is spent on gains
that diverge under the zero-order hold. With ``--report``, the
best result is recorded in ``<report>/tuned.json`` and shown by ``prr-report``.

With ``--slurm-workers N`` the trials run as N SLURM jobs (workers) that share the study's
storage, each proposing and running trials until its share is done; the command waits for
them and prints the best as usual (docs/cluster.md says why workers rather than one job per
trial).
"""

from __future__ import annotations

import argparse
import math
import re
import shlex
from pathlib import Path

import optuna

from prr_experiments import options
from prr_experiments.allowed import Integer, Number
from prr_experiments.cli import tune_conditions
from prr_experiments.sim.interrupts import interruptible
from prr_experiments.tuning.conditions import ConditionError
from prr_experiments.tuning.objective import trial_outcome
from prr_experiments.tuning.record import TUNED_FILE, TunedFileError, read_tuned, write_tuned
from prr_experiments.tuning.search_spaces import SEARCH_SPACES, edges
from prr_experiments.tuning.study import (
    DEFAULT_REFERENCE,
    TuningSpec,
    best_feasible,
    open_study,
    run_worker,
    tune,
    tuned_result,
)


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

    Each job is a :func:`~prr_experiments.tuning.study.run_worker` (one core, 2 GB) with its
    own seed; the study's storage must be reachable from every node (SQLite on a shared
    filesystem for a few workers, an RDB server for many). Returns the ids of the workers'
    jobs.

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


#: What each number option allows (refused while the command line is read: ``options``).
TRIALS = Integer(1, 1_000_000)
TORQUE_LIMIT = Number(0.0, low_open=True, unit="N*m")
#: numpy's seeds, which Optuna's samplers take: [0, 2**32).
SEED = Integer(0, 2**32 - 1)
SLURM_WORKERS = Integer(0, 10_000)
SLURM_TIMEOUT_MIN = Integer(1, 525_600)
SLURM_POLL_S = Number(0.0, 3600.0, low_open=True, unit="s")


def build_parser() -> argparse.ArgumentParser:
    """``prr-tune``'s options (the multi-condition ones: :mod:`.tune_conditions`)."""
    # The whole docstring as written (its first sentence spans two lines), less its markup.
    description = re.sub(r":func:`([^`]+)`", r"\1", __doc__).replace("``", "")
    parser = argparse.ArgumentParser(
        prog="prr-tune",
        description=description,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--controller", required=True, choices=sorted(SEARCH_SPACES))
    parser.add_argument("--trials", type=options.integer(TRIALS), default=40)
    parser.add_argument(
        "--storage", type=options.sqlite_storage, default="sqlite:///outputs/tune.db"
    )
    parser.add_argument("--study", default=None, help="study name (default: from the settings)")
    parser.add_argument("--objective", default="position_err_rms_mm")
    parser.add_argument(
        "--torque-limit",
        type=options.number(TORQUE_LIMIT, inf_means="no limit"),
        default=math.inf,
        help="N*m",
    )
    parser.add_argument("--seed", type=options.integer(SEED), default=0)
    parser.add_argument(
        "--report", type=options.folder, default=None, help="report folder for tuned.json"
    )
    parser.add_argument(
        "--slurm-workers",
        type=options.integer(SLURM_WORKERS),
        default=0,
        help="run the trials as this many SLURM jobs sharing --storage (default 0: here)",
    )
    parser.add_argument("--slurm-partition", default=None, help="SLURM partition of the workers")
    parser.add_argument(
        "--slurm-timeout-min",
        type=options.integer(SLURM_TIMEOUT_MIN),
        default=60,
        help="per worker",
    )
    parser.add_argument(
        "--slurm-poll-s",
        type=options.number(SLURM_POLL_S),
        default=10.0,
        help="squeue poll period (s)",
    )
    parser.add_argument("overrides", nargs="*", help="prr-run overrides, e.g. payload=one_kg")
    tune_conditions.add_arguments(parser)
    return parser


def _check(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    """Refuse combinations of options that no study can take (exit status 2); each value on
    its own was checked by its ``type``."""
    reference = shlex.split(args.reference)
    given = [("overrides", args.overrides), ("--reference", reference)]
    given += [("--condition", shlex.split(text)) for text in args.condition or []]
    for option, overrides in given:
        for text in overrides:
            if "=" not in text:
                parser.error(
                    f"{option} {text!r} is not allowed: prr-run overrides, each key=value "
                    "(e.g. payload=one_kg)"
                )
    if reference != list(DEFAULT_REFERENCE) and not tune_conditions.wanted(args):
        parser.error("--reference is not allowed without --experiment or --condition")
    if args.slurm_workers and args.storage.startswith("sqlite:///:memory:"):
        parser.error("--storage = sqlite:///:memory: is not allowed with --slurm-workers")
    if tune_conditions.wanted(args) and args.slurm_workers:
        parser.error("--slurm-workers is not allowed with --experiment or --condition")
    if args.report is not None:
        # Refused now, not after the trials: the record is added to what the file holds.
        try:
            read_tuned(args.report / TUNED_FILE)
        except TunedFileError as error:
            parser.error(f"--report = {args.report}: {error}")


def _slurm_folder(storage: str) -> Path:
    """Where the workers' logs go: beside an SQLite study, else under outputs/."""
    if storage.startswith("sqlite:///"):
        return Path(storage.removeprefix("sqlite:///")).parent / "prr-tune-slurm"
    return Path("outputs") / "prr-tune-slurm"


def _run(args: argparse.Namespace, spec: TuningSpec) -> optuna.Study:
    """Run the trials here (with a progress bar) or as SLURM workers; the study after them."""
    if not args.slurm_workers:
        return tune(spec, args.trials, args.storage, args.study, args.seed, progress_bar=True)
    study, _ = open_study(spec, args.storage, args.study, args.seed)
    tune_on_slurm(
        study,
        args.storage,
        args.trials,
        args.slurm_workers,
        _slurm_folder(args.storage),
        args.seed,
        args.slurm_partition,
        args.slurm_timeout_min,
        args.slurm_poll_s,
    )
    return optuna.load_study(study_name=study.study_name, storage=args.storage)


def _report(args, spec: TuningSpec, study: optuna.Study, best: optuna.trial.FrozenTrial) -> None:
    """Print the best trial: its gains, per condition or how to rerun it, gains at an edge."""
    gains = ", ".join(f"{k}={v:.6g}" for k, v in best.params.items())
    if spec.one_condition:
        print(f"prr-tune: study {study.study_name!r}, {len(study.trials)} trials")
        print(f"best {args.objective} = {best.value:.6g} with {gains}")
        rerun = [*spec.conditions[0], *(f"controller.{k}={v!r}" for k, v in best.params.items())]
        print(f"rerun it: prr-run controller={spec.controller} {shlex.join(rerun)}")
    else:
        print(
            f"prr-tune: study {study.study_name!r}, {len(study.trials)} trials, "
            f"{len(spec.conditions)} conditions"
        )
        print(
            f"best mean normalized {args.objective} = {best.value:.6g} "
            f"(reference: {args.reference}) with {gains}"
        )
        for index, value in enumerate(trial_outcome(best)["normalized_errors"]):
            print(f"  condition #{index} ({' '.join(spec.conditions[index])}): {value:.4g}")
    for gain, edge in edges(spec.controller, best.params).items():
        low, high = SEARCH_SPACES[spec.controller][gain]
        print(
            f"AT THE EDGE: {gain} = {best.params[gain]:.4g} is at the {edge} end of its search "
            f"range [{low:g}, {high:g}]: a wider range might do better"
        )


def main(argv: list[str] | None = None) -> None:
    parser = build_parser()
    args = parser.parse_args(argv)
    _check(args, parser)
    if args.storage.startswith("sqlite:///"):
        Path(args.storage.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    try:
        with interruptible():
            spec = tune_conditions.spec_from(args, parser)
            study = _run(args, spec)
    except ConditionError as error:
        parser.exit(2, f"prr-tune: error: {error}\n")
    except KeyboardInterrupt:
        # Optuna has marked the trial that was running as failed; the others are stored.
        parser.exit(
            130,
            f"prr-tune: interrupted; the finished trials are kept in {args.storage}: the same "
            "command continues the same study\n",
        )
    best = best_feasible(study)
    if best is None:
        everywhere = "" if spec.one_condition else " on every condition"
        raise SystemExit(
            f"prr-tune: no feasible trial in {len(study.trials)} "
            f"(torque limit {args.torque_limit} N*m{everywhere})"
        )
    _report(args, spec, study, best)
    if args.report is not None:
        path = write_tuned(args.report / TUNED_FILE, spec.controller, tuned_result(study, best))
        print(f"recorded in {path}")


if __name__ == "__main__":
    main()
