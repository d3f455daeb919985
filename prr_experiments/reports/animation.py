"""An animation of one run: the mechanism doing its move, as ``mechanism.gif`` (and
``mechanism.mp4`` when ffmpeg is present).

Each frame draws the guides, the sliders, the links and the platform at the run's pose, the
desired platform's outline, the path the platform centre has traced and the desired one, and
the time. A controller's pose errors are often far below what a picture shows (tenths of a
millimetre on a half-metre mechanism): the drawn pose is then ``X_d + k (X - X_d)`` with the
magnification ``k`` stated on every frame, and the sliders and links drawn for that pose by
the robot's own inverse kinematics. Only reads a
:class:`~prr_experiments.sim.SimulationResult`; it never simulates.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import animation  # noqa: E402

from prr_experiments.io import write_atomic_named  # noqa: E402

GIF_NAME = "mechanism.gif"
MP4_NAME = "mechanism.mp4"
#: A drawn position error this large (m) is plainly visible beside the 100 mm platform.
VISIBLE_POSITION_ERROR = 0.01
#: The largest drawn orientation error (rad): more would turn the platform implausibly.
MAX_DRAWN_ANGLE_ERROR = math.radians(10.0)
#: Frames of the animation at most (the samples are thinned evenly to this many).
MAX_FRAMES = 90
FRAMES_PER_SECOND = 15
#: Frame size (inches) and resolution: 800 x 400 pixels.
FIGURE_SIZE = (10.0, 5.0)
DPI = 80
#: Half the side of the close-up around the platform's path (m).
CLOSE_UP_MARGIN = 0.07


@dataclass(frozen=True)
class MechanismPoints:
    """Where the mechanism's parts are at one pose, fixed frame (m).

    Attributes
    ----------
    sliders : ndarray, shape (3, 2)
        Each slider's joint, ``g_i + rho_i u_i``.
    joints : ndarray, shape (3, 2)
        Each platform joint, ``p + R(phi) b_i``.
    """

    sliders: np.ndarray
    joints: np.ndarray


def mechanism_points(robot, pose) -> MechanismPoints:
    """The sliders and platform joints of ``robot`` at ``pose`` (x, y, phi in m, m, rad), the
    slider positions from :meth:`PRRRobot.inverse_kinematics` (unchecked: a magnified pose
    may leave the strokes, and the picture should still show it)."""
    pose = np.asarray(pose, dtype=float)
    geometry = robot.geometry_record
    q = robot.inverse_kinematics(pose, check=False)
    cos_phi, sin_phi = math.cos(pose[2]), math.sin(pose[2])
    rotation = np.array([[cos_phi, -sin_phi], [sin_phi, cos_phi]])
    return MechanismPoints(
        sliders=geometry.guide_points + q[:, None] * geometry.guide_directions,
        joints=pose[:2] + geometry.platform_joints @ rotation.T,
    )


def magnification(pose_error: np.ndarray) -> float:
    """The factor the pose errors are drawn with: 1 if the largest position error is already
    visible (:data:`VISIBLE_POSITION_ERROR`), else the largest of 1, 2, 5, 10, 20, 50, ...
    that draws it no larger than that and no orientation error beyond
    :data:`MAX_DRAWN_ANGLE_ERROR`.

    Parameters
    ----------
    pose_error : ndarray, shape (n, 3)
        ``X - X_d`` (m, m, rad).

    Returns
    -------
    float
        The magnification, at least 1.
    """
    error = np.asarray(pose_error, dtype=float)
    position = float(np.max(np.hypot(error[:, 0], error[:, 1]), initial=0.0))
    angle = float(np.max(np.abs(error[:, 2]), initial=0.0))
    if position >= VISIBLE_POSITION_ERROR or (position == 0.0 and angle == 0.0):
        return 1.0
    limit = min(
        VISIBLE_POSITION_ERROR / position if position > 0 else math.inf,
        MAX_DRAWN_ANGLE_ERROR / angle if angle > 0 else math.inf,
    )
    factor = 1.0
    for decade in range(12):
        for step in (1.0, 2.0, 5.0):
            candidate = step * 10.0**decade
            if candidate <= limit:
                factor = candidate
    return factor


def frame_indices(samples: int, frames: int = MAX_FRAMES) -> np.ndarray:
    """At most ``frames`` sample indices, evenly spread from the first to the last sample."""
    if samples < 1:
        raise ValueError(f"samples = {samples} is not allowed: at least 1")
    return np.unique(np.linspace(0, samples - 1, min(samples, frames)).round().astype(int))


def _closed(points: np.ndarray) -> np.ndarray:
    return np.vstack([points, points[:1]]) * 1e3


class _Drawing:
    """The artists of both panels (whole mechanism, close-up) and how a frame moves them."""

    def __init__(self, robot, result, factor: float, indices: np.ndarray):
        self.robot, self.result, self.factor = robot, result, factor
        self.drawn = result.pose_desired + factor * (result.pose - result.pose_desired)
        self.figure, axes = plt.subplots(1, 2, figsize=FIGURE_SIZE, dpi=DPI)
        self.panels = []
        geometry = robot.geometry_record
        every = [mechanism_points(robot, self.drawn[k]) for k in indices]
        sliders = np.stack([p.sliders for p in every])  # (frames, 3, 2)
        guides = []
        for leg in range(3):
            along = (sliders[:, leg] - geometry.guide_points[leg]) @ geometry.guide_directions[leg]
            guides.append(
                geometry.guide_points[leg]
                + np.outer([along.min() - 0.05, along.max() + 0.05], geometry.guide_directions[leg])
            )
        everything = np.concatenate([*guides, *(p.joints for p in every)]) * 1e3
        low, high = everything.min(axis=0) - 20.0, everything.max(axis=0) + 20.0
        path = np.concatenate([self.drawn[:, :2], result.pose_desired[:, :2]]) * 1e3
        centre = (path.min(axis=0) + path.max(axis=0)) / 2
        half = np.ptp(path, axis=0).max() / 2 + CLOSE_UP_MARGIN * 1e3
        for axis, (lower, upper) in zip(
            axes, ((low, high), (centre - half, centre + half)), strict=True
        ):
            axis.set_aspect("equal")
            axis.set_xlim(lower[0], upper[0])
            axis.set_ylim(lower[1], upper[1])
            axis.set_xlabel("x (mm)")
            axis.grid(alpha=0.25)
            for ends in guides:
                axis.plot(*(ends.T * 1e3), color="0.35", lw=3, solid_capstyle="butt", zorder=1)
            axis.plot(*(result.pose_desired[:, :2].T * 1e3), ":", color="tab:red", lw=1.2)
            self.panels.append(
                {
                    "outline": axis.plot([], [], "--", color="tab:red", lw=1.5)[0],
                    "platform": axis.fill([0], [0], color="tab:blue", alpha=0.35, lw=1.5)[0],
                    "links": [axis.plot([], [], "-", color="tab:blue", lw=2)[0] for _ in range(3)],
                    "sliders": axis.plot([], [], "s", color="0.1", ms=9, zorder=4)[0],
                    "trace": axis.plot([], [], "-", color="tab:blue", lw=1.2)[0],
                }
            )
        axes[0].set_ylabel("y (mm)")
        axes[0].set_title("mechanism")
        axes[1].set_title("close-up of the platform's path")
        axes[1].legend(
            [self.panels[1]["platform"], self.panels[1]["outline"], self.panels[1]["trace"]],
            ["platform (drawn pose)", "desired platform", "path traced (desired: dotted)"],
            loc="lower right",
            fontsize=8,
        )
        self.clock = axes[0].text(
            0.02, 0.97, "", transform=axes[0].transAxes, va="top", family="monospace"
        )
        magnified = (
            f"pose error drawn x{factor:g} (drawn pose = X_d + {factor:g} (X - X_d))"
            if factor != 1.0
            else "pose error drawn to scale"
        )
        self.figure.suptitle(
            f"{result.controller}, {result.control_rate / 1e3:g} kHz: {magnified}", fontsize=11
        )
        self.figure.tight_layout()

    def update(self, k: int) -> list:
        drawn = mechanism_points(self.robot, self.drawn[k])
        desired = mechanism_points(self.robot, self.result.pose_desired[k])
        for panel in self.panels:
            panel["outline"].set_data(*_closed(desired.joints).T)
            panel["platform"].set_xy(_closed(drawn.joints))
            for leg, link in enumerate(panel["links"]):
                link.set_data(*(np.vstack([drawn.sliders[leg], drawn.joints[leg]]).T * 1e3))
            panel["sliders"].set_data(*(drawn.sliders.T * 1e3))
            panel["trace"].set_data(*(self.drawn[: k + 1, :2].T * 1e3))
        self.clock.set_text(f"t = {self.result.time[k] * 1e3:6.2f} ms")
        return []


def write_animation(robot, result, out_dir: Path, frames: int = MAX_FRAMES) -> list[Path]:
    """Write ``mechanism.gif`` (and ``mechanism.mp4`` when matplotlib finds ffmpeg) into
    ``out_dir``.

    Parameters
    ----------
    robot : PRRRobot
        The plant's robot (its geometry places the guides, sliders and joints).
    result : SimulationResult
        The run, at least one sample.
    out_dir : pathlib.Path
        The folder (created if needed).
    frames : int
        The most frames to draw (:func:`frame_indices`).

    Returns
    -------
    list of pathlib.Path
        The files written, the GIF first.
    """
    indices = frame_indices(result.time.size, frames)
    drawing = _Drawing(robot, result, magnification(result.pose_error), indices)
    movie = animation.FuncAnimation(
        drawing.figure, drawing.update, frames=[int(k) for k in indices], blit=False
    )
    written = [
        write_atomic_named(
            Path(out_dir) / GIF_NAME,
            lambda path: movie.save(path, writer=animation.PillowWriter(fps=FRAMES_PER_SECOND)),
        )
    ]
    if animation.writers.is_available("ffmpeg"):
        written.append(
            write_atomic_named(
                Path(out_dir) / MP4_NAME,
                lambda path: movie.save(
                    path, writer=animation.FFMpegWriter(fps=FRAMES_PER_SECOND, bitrate=800)
                ),
            )
        )
    plt.close(drawing.figure)
    return written
