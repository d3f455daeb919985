"""One module per config group: its schemas (with what each key allows and when it
applies), its builders and its :class:`~prr_experiments.config.registry.Group`; ``experiment``
holds the top-level schema."""

from prr_experiments.config.groups import (
    actuator,
    controller,
    disturbance,
    estimator,
    friction,
    mismatch,
    payload,
    population,
    robot,
    sim,
    tracking,
    trajectory,
)
from prr_experiments.config.registry import Group

#: Every config group, in the order of the top-level schema (and of the up-front checks).
GROUPS: tuple[Group, ...] = (
    robot.GROUP,
    payload.GROUP,
    trajectory.GROUP,
    controller.GROUP,
    estimator.GROUP,
    sim.GROUP,
    friction.GROUP,
    disturbance.GROUP,
    actuator.GROUP,
    mismatch.GROUP,
    population.GROUP,
    tracking.GROUP,
)
