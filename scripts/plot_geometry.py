"""Draw the default P-R-R geometry at the paper's start and end poses (docs/model.md figure).

Usage: ``python scripts/plot_geometry.py [OUTPUT.png]`` (default ``docs/figures/geometry.png``).
"""

from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from prr_experiments.reports.animation import mechanism_points
from prr_experiments.robot import PRRRobot
from prr_experiments.trajectories import PAPER_END, PAPER_START


def draw_pose(axis, robot: PRRRobot, pose, colour: str, label: str) -> None:
    pose = np.asarray(pose, dtype=float)
    robot.check_pose(pose)
    points = mechanism_points(robot, pose)
    sliders, joints = points.sliders, points.joints
    triangle = np.vstack([joints, joints[:1]]) * 1e3
    axis.fill(triangle[:, 0], triangle[:, 1], color=colour, alpha=0.25)
    axis.plot(triangle[:, 0], triangle[:, 1], color=colour, lw=1.5, label=label)
    for leg in range(3):
        link = np.vstack([sliders[leg], joints[leg]]) * 1e3
        axis.plot(link[:, 0], link[:, 1], color=colour, lw=2)
        axis.plot(*(sliders[leg] * 1e3), "s", color=colour, ms=7)
    axis.plot(pose[0] * 1e3, pose[1] * 1e3, "+", color=colour, ms=10)


def main(argv: list[str]) -> None:
    output = Path(argv[0]) if argv else Path("docs/figures/geometry.png")
    robot = PRRRobot.default()
    geometry = robot.geometry
    figure, axis = plt.subplots(figsize=(7, 7))
    for leg in range(3):
        ends = geometry.guide_points[leg] + np.outer([-0.3, 0.3], geometry.guide_directions[leg])
        axis.plot(ends[:, 0] * 1e3, ends[:, 1] * 1e3, "k--", lw=0.8)
        axis.annotate(
            f"guide {leg + 1}", geometry.guide_points[leg] * 1e3 * 1.12, ha="center", fontsize=9
        )
    draw_pose(axis, robot, PAPER_START, "tab:blue", "start (0, 0, 10 deg)")
    draw_pose(axis, robot, PAPER_END, "tab:red", "end (20 mm, 10 mm, 60 deg)")
    axis.set_aspect("equal")
    axis.set_xlim(-260, 260)
    axis.set_ylim(-200, 300)
    axis.set_xlabel("x (mm)")
    axis.set_ylabel("y (mm)")
    axis.set_title("Default P-R-R geometry (assumed layout), paper start and end poses")
    axis.legend(loc="upper right")
    axis.grid(alpha=0.3)
    output.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(output, dpi=120, bbox_inches="tight")
    print(f"wrote {output}")


if __name__ == "__main__":
    main(sys.argv[1:])
