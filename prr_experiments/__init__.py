"""Experiment runner for adaptive synchronization control of a P-R-R planar parallel manipulator.

The package implements the model and controllers of "Adaptive Synchronization Control of a
Planar Parallel Manipulator" (see ``docs/`` and the project's SPEC for every decision where the
paper is silent or inconsistent).
"""

from prr_experiments.robot import PRRRobot, RobotGeometry, RobotParameters

__all__ = ["PRRRobot", "RobotGeometry", "RobotParameters"]
__version__ = "0.1.0"
