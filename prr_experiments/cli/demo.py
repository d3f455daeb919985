"""Model demo: the paper's start and end poses and the peak motor torque of its move.

Run as ``prr-demo`` (or ``python -m prr_experiments.cli.demo``). Pure model: inverse kinematics at
the two poses and inverse dynamics along the paper's 20 ms move (50-degree reading, SPEC 4),
sampled every ``dt`` seconds.
"""

from __future__ import annotations

import argparse

import numpy as np

from prr_experiments.published import TABLE_2
from prr_experiments.robot import PRRRobot
from prr_experiments.trajectories import paper


def move_torques(robot: PRRRobot, trajectory, dt: float = 1e-5):
    """Motor torques (N*m) of ``trajectory`` by inverse dynamics, shape (n, 3), and the times."""
    times = np.arange(0.0, trajectory.duration + 0.5 * dt, dt)
    poses, rates, accels = trajectory.evaluate(times)
    forces = np.array(
        [robot.inverse_dynamics(p, v, a) for p, v, a in zip(poses, rates, accels, strict=True)]
    )
    return times, robot.motor_torque(forces)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--dt", type=float, default=1e-5, help="sampling step of the move (s)")
    args = parser.parse_args(argv)
    robot = PRRRobot.default()
    trajectory = paper()
    print("P-R-R model demo (default geometry preset, paper Table 1 parameters)")
    for label, pose in (("start", trajectory.start), ("end", trajectory.end)):
        q = robot.inverse_kinematics(pose)
        print(
            f"  {label:5s} pose x = {pose[0] * 1e3:7.3f} mm, y = {pose[1] * 1e3:7.3f} mm, "
            f"phi = {np.rad2deg(pose[2]):6.2f} deg  ->  rho = "
            + ", ".join(f"{value * 1e3:.3f}" for value in q)
            + " mm"
        )
    times, torques = move_torques(robot, trajectory, args.dt)
    sample, motor = np.unravel_index(np.argmax(np.abs(torques)), torques.shape)
    print(
        f"  peak motor torque of the paper's move (inverse dynamics, dt = {args.dt:g} s): "
        f"{torques[sample, motor]:+.3f} N*m on motor {motor + 1} "
        f"at t = {times[sample] * 1e3:.2f} ms (paper Table 2: {TABLE_2['torque_max_Nm']} N*m)"
    )


if __name__ == "__main__":
    main()
