"""The multi-condition mode of ``prr-tune`` (``--experiment <preset>`` or repeated
``--condition "<overrides>"``): its options, and what the command line tunes
(:class:`~prr_experiments.tuning.study.TuningSpec`). The work is in
:mod:`prr_experiments.tuning`."""

from __future__ import annotations

import argparse
import shlex

from prr_experiments.tuning.conditions import (
    override_conditions,
    preset_conditions,
    shipped_presets,
)
from prr_experiments.tuning.study import DEFAULT_REFERENCE, OVERRIDE_SETS, TuningSpec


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
        # The shipped presets, named up front: Hydra reads experiment=0 as a number and fails.
        choices=shipped_presets(),
        metavar="PRESET",
        help="an experiment preset whose hydra.sweeper.params lists the training conditions "
        "(one of %(choices)s)",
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


def spec_from(args: argparse.Namespace, parser: argparse.ArgumentParser) -> TuningSpec:
    """What the command line tunes: the positional overrides as the one condition, or the
    conditions of ``--experiment`` or ``--condition`` normalized by ``--reference``.

    Raises
    ------
    ConditionError
        If a condition cannot be built (:mod:`prr_experiments.tuning.conditions`).
    """
    settings = {"objective": args.objective, "torque_limit": args.torque_limit}
    if not wanted(args):
        return TuningSpec(args.controller, [list(args.overrides)], **settings)
    if args.experiment is not None and args.condition is not None:
        parser.error("give --experiment or --condition, not both")
    if args.experiment is not None:
        conditions = preset_conditions(args.experiment, args.overrides)
        label = args.experiment
    else:
        conditions = override_conditions(args.condition, args.overrides)
        label = OVERRIDE_SETS
    reference = shlex.split(args.reference)
    return TuningSpec(args.controller, conditions, reference=reference, label=label, **settings)
