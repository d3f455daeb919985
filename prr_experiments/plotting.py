"""Figures of one run: the paper's Figures 2-4 and the parameter estimates.

Plotting only reads a :class:`~prr_experiments.sim.SimulationResult`; it never simulates.
"""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from prr_experiments.metrics import AXES, AXIS_SCALE, AXIS_UNIT  # noqa: E402
from prr_experiments.robot import PARAMETER_NAMES  # noqa: E402


def _label(result) -> str:
    label = f"{result.controller}, {result.control_rate / 1e3:g} kHz"
    if result.oracle:
        label += ", ORACLE estimator (simulation only)"
    return label


def pose_figure(result):
    """Paper Figure 2: actual (solid) and desired (dashed) x, y, phi."""
    figure, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    time_ms = result.time * 1e3
    for j, (axis, name) in enumerate(zip(axes, AXES, strict=True)):
        scale = AXIS_SCALE[name]
        axis.plot(time_ms, result.pose[:, j] * scale, "-", label="actual")
        axis.plot(time_ms, result.pose_desired[:, j] * scale, "--", label="desired")
        axis.set_ylabel(f"{name} ({AXIS_UNIT[name]})")
        axis.grid(alpha=0.3)
    axes[0].legend()
    axes[0].set_title(f"Platform pose ({_label(result)})")
    axes[-1].set_xlabel("time (ms)")
    return figure


def pose_error_figure(result):
    """Paper Figure 3: pose error x, y (mm) and phi (deg)."""
    figure, axes = plt.subplots(3, 1, figsize=(7, 7), sharex=True)
    time_ms = result.time * 1e3
    error = result.pose_error
    for j, (axis, name) in enumerate(zip(axes, AXES, strict=True)):
        axis.plot(time_ms, error[:, j] * AXIS_SCALE[name])
        axis.set_ylabel(f"{name} error ({AXIS_UNIT[name]})")
        axis.grid(alpha=0.3)
    axes[0].set_title(f"Pose error, actual - desired ({_label(result)})")
    axes[-1].set_xlabel("time (ms)")
    return figure


def torque_figure(result):
    """Paper Figure 4: the three motor torques (N*m)."""
    figure, axis = plt.subplots(figsize=(7, 4))
    for motor in range(3):
        axis.step(
            result.time * 1e3, result.torque[:, motor], where="post", label=f"motor {motor + 1}"
        )
    axis.set_xlabel("time (ms)")
    axis.set_ylabel("motor torque (N*m)")
    axis.set_title(f"Motor torques ({_label(result)})")
    axis.grid(alpha=0.3)
    axis.legend()
    return figure


def parameter_figure(result):
    """Estimates of every parameter relative to its true value at the same time (a payload
    step changes the truth mid-run)."""
    figure, axis = plt.subplots(figsize=(7, 4))
    ratio = result.theta_hat / result.theta_true_series
    for j, name in enumerate(PARAMETER_NAMES):
        if np.ptp(ratio[:, j]) > 0 or abs(ratio[0, j] - 1) > 1e-12:
            axis.plot(result.time * 1e3, ratio[:, j], label=name)
    axis.axhline(1.0, color="k", lw=0.8, ls=":")
    axis.set_xlabel("time (ms)")
    axis.set_ylabel("estimate / true value")
    axis.set_title(f"Parameter estimates, estimator {result.estimator} ({_label(result)})")
    axis.grid(alpha=0.3)
    if axis.get_legend_handles_labels()[0]:
        axis.legend()
    return figure


FIGURES = {
    "fig2_pose.png": pose_figure,
    "fig3_pose_error.png": pose_error_figure,
    "fig4_torque.png": torque_figure,
    "parameters.png": parameter_figure,
}
