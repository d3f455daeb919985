"""The multi-condition mode of ``prr-tune`` (``--experiment <preset>`` or repeated
``--condition "<overrides>"``): its options, and the run from the parsed command line. The
work is in :mod:`prr_experiments.tuning`."""

from __future__ import annotations

import argparse
import shlex

from prr_experiments.search_spaces import SEARCH_SPACES
from prr_experiments.tuning.conditions import (
    ConditionError,
    override_conditions,
    preset_conditions,
)
from prr_experiments.tuning.study import (
    DEFAULT_REFERENCE,
    OVERRIDE_SETS,
    edges,
    record_conditions,
    tune_conditions,
)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    """The options of the multi-condition mode."""
    group = parser.add_argument_group(
        "several conditions",
        "tune for the mean normalized error over training conditions: each condition's "
        "objective divided by the reference controller's on the same condition and seeds, "
        "averaged over replicates, then over conditions; one torque limit for all",
    )
    group.add_argument(
        "--experiment",
        default=None,
        help="an experiment preset whose hydra.sweeper.params lists the training conditions",
    )
    group.add_argument(
        "--condition",
        action="append",
        default=None,
        help='a training condition as overrides, e.g. "disturbance=step sim.replicates=20" '
        "(repeat for several)",
    )
    group.add_argument(
        "--reference",
        default=" ".join(DEFAULT_REFERENCE),
        help="overrides of the reference controller that normalizes each condition "
        "(default: %(default)s, PD at its documented gains)",
    )


def wanted(args: argparse.Namespace) -> bool:
    """Whether the command line asks for the multi-condition mode."""
    return args.experiment is not None or args.condition is not None


def run(args: argparse.Namespace, parser: argparse.ArgumentParser) -> None:
    """Tune over the conditions of ``args``, print the best and record it."""
    if args.experiment is not None and args.condition is not None:
        parser.error("give --experiment or --condition, not both")
    try:
        if args.experiment is not None:
            conditions = preset_conditions(args.experiment, args.overrides)
            label = args.experiment
        else:
            conditions = override_conditions(args.condition, args.overrides)
            label = OVERRIDE_SETS
        study = tune_conditions(
            args.controller,
            conditions,
            args.trials,
            args.storage,
            args.study,
            args.objective,
            args.torque_limit,
            args.seed,
            shlex.split(args.reference),
            label,
        )
    except ConditionError as error:
        parser.exit(2, f"prr-tune: error: {error}\n")
    from prr_experiments.cli.tune import best_feasible

    best = best_feasible(study)
    if best is None:
        raise SystemExit(
            f"prr-tune: no feasible trial in {len(study.trials)} "
            f"(torque limit {args.torque_limit} N*m on every condition)"
        )
    print(
        f"prr-tune: study {study.study_name!r}, {len(study.trials)} trials, "
        f"{len(conditions)} conditions"
    )
    print(
        f"best mean normalized {args.objective} = {best.value:.6g} "
        f"(reference: {args.reference}) with "
        + ", ".join(f"{k}={v:.6g}" for k, v in best.params.items())
    )
    for index, value in enumerate(best.user_attrs["normalized_errors"]):
        print(f"  condition #{index} ({' '.join(conditions[index])}): {value:.4g}")
    for gain, edge in edges(args.controller, best.params).items():
        low, high = SEARCH_SPACES[args.controller][gain]
        print(
            f"AT THE EDGE: {gain} = {best.params[gain]:.4g} is at the {edge} end of its search "
            f"range [{low:g}, {high:g}]: a wider range might do better"
        )
    if args.report is not None:
        print(f"recorded in {record_conditions(args.report, study, best)}")
