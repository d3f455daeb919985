"""``prr-tune``: tune a controller's gains with Optuna, for the smallest pose error under a
torque limit; the fair "each controller at its best" comparison.

    prr-tune --controller as --trials 60 [--torque-limit 30] [--storage sqlite:///outputs/tune.db]
             [--report reports/sync-benefit] [override ...]

The study lives in SQLite storage (``--storage``), so rerunning the same command resumes it
with more trials. Each trial composes the same config as ``prr-run`` (``controller=<name>`` plus
the given overrides and the sampled gains) and runs it through
:func:`prr_experiments.experiment.run_experiment`. Trials whose peak motor torque exceeds the
limit are infeasible (Optuna constraints), failed runs are penalized. The gains are sampled
within 90 % of the sampled-data stability limit of the conditions' control rate
(:func:`prr_experiments.search_spaces.suggest_gains`), so no trial is spent on gains that
diverge under the zero-order hold. With ``--report``, the
best result is recorded in ``<report>/tuned.json`` and shown by ``prr-report``.
"""

from __future__ import annotations

import argparse
import json
import math
import re
from pathlib import Path

import optuna

from prr_experiments.experiment import build_experiment, load_config, run_experiment
from prr_experiments.io import write_json
from prr_experiments.sampled_limit import lightest_joint_mass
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
    study.optimize(
        make_objective(controller, overrides, objective, torque_limit),
        n_trials=trials,
        show_progress_bar=progress_bar,
    )
    return study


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
    parser.add_argument("overrides", nargs="*", help="prr-run overrides, e.g. payload=one_kg")
    # Imported here: the multi-condition mode's modules import this one's PENALTY.
    from prr_experiments.cli import tune_conditions

    tune_conditions.add_arguments(parser)
    args = parser.parse_args(argv)
    if args.trials < 1:
        parser.error(f"--trials = {args.trials} is not allowed: at least 1")
    if args.storage.startswith("sqlite:///"):
        Path(args.storage.removeprefix("sqlite:///")).parent.mkdir(parents=True, exist_ok=True)
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    if tune_conditions.wanted(args):
        tune_conditions.run(args, parser)
        return
    study = tune(
        args.controller,
        args.trials,
        args.storage,
        args.study,
        args.overrides,
        args.objective,
        args.torque_limit,
        args.seed,
        progress_bar=True,
    )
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
