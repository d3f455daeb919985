"""Simulate the paper's move with each controller; print Table-2-style maxima beside the paper's.

Usage: ``python scripts/paper_table.py [CONTROL_RATE_HZ]`` (default 10000).
"""

import sys

from prr_experiments import PRRRobot
from prr_experiments import trajectories as tr
from prr_experiments.control import adaptive_controller, as_controller, pd_controller
from prr_experiments.metrics import run_metrics
from prr_experiments.published import TABLE_2
from prr_experiments.sim import SimSettings, reference_samples, sample_times, simulate

rate = float(sys.argv[1]) if len(sys.argv) > 1 else 10_000.0
robot = PRRRobot.default()
trajectory = tr.paper()
settings = SimSettings(control_rate=rate)
references = reference_samples(trajectory, sample_times(0.03, rate))
controllers = {
    "as": as_controller(robot, control_rate=rate, references=references),
    "adaptive": adaptive_controller(robot, control_rate=rate, references=references),
    "pd": pd_controller(robot, control_rate=rate),
}
keys = ("x_err_max_mm", "y_err_max_mm", "phi_err_max_deg", "torque_max_Nm")
print(f"paper move, {rate:g} Hz control, no payload (nominal = true parameters)")
print(f"{'':10s}" + "".join(f"{key:>17s}" for key in keys))
print(f"{'paper A-S':10s}" + "".join(f"{TABLE_2[key]:17.3f}" for key in keys))
for name, controller in controllers.items():
    metrics = run_metrics(simulate(robot, controller, trajectory, settings))
    print(f"{name:10s}" + "".join(f"{metrics[key]:17.3f}" for key in keys))
