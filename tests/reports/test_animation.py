"""The mechanism's animation: where the parts are, how much errors are magnified, the file."""

import numpy as np
import pytest
from matplotlib import animation
from PIL import Image

from prr_experiments import trajectories as tr
from prr_experiments.control import pd_controller
from prr_experiments.reports.animation import (
    GIF_NAME,
    MAX_DRAWN_ANGLE_ERROR,
    MP4_NAME,
    VISIBLE_POSITION_ERROR,
    frame_indices,
    magnification,
    mechanism_points,
    write_animation,
)
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import SimSettings, simulate
from prr_experiments.trajectories import PAPER_END, PAPER_START


@pytest.mark.parametrize("pose", [PAPER_START, PAPER_END])
def test_links_join_sliders_on_their_guides_to_the_platform_joints(pose):
    robot = PRRRobot.default()
    points = mechanism_points(robot, pose)
    geometry = robot.geometry_record
    # Every link has the link length, and every slider is on its guide.
    lengths = np.linalg.norm(points.joints - points.sliders, axis=1)
    np.testing.assert_allclose(lengths, geometry.link_lengths, rtol=1e-9)
    offsets = points.sliders - geometry.guide_points
    cross = (
        offsets[:, 0] * geometry.guide_directions[:, 1]
        - offsets[:, 1] * geometry.guide_directions[:, 0]
    )
    np.testing.assert_allclose(cross, 0.0, atol=1e-12)
    # Each platform joint is at its own distance from the platform centre (a rigid platform).
    assert np.linalg.norm(points.joints - np.asarray(pose[:2]), axis=1) == pytest.approx(
        np.linalg.norm(geometry.platform_joints, axis=1)
    )


def test_magnification_draws_small_errors_visibly_and_leaves_visible_ones():
    error = np.zeros((5, 3))
    error[2, 0] = 0.3e-3  # 0.3 mm: 20 x gives 6 mm, 50 x would give 15 mm > 10 mm
    assert magnification(error) == 20.0
    error[2, 2] = np.radians(0.25)  # 0.25 deg: 20 x gives 5 deg, within the 10 deg cap
    assert magnification(error) == 20.0
    error[2, 2] = np.radians(1.0)  # 1 deg: at most 10 x
    assert magnification(error) == 10.0
    assert magnification(np.full((3, 3), VISIBLE_POSITION_ERROR)) == 1.0
    assert magnification(np.zeros((3, 3))) == 1.0
    assert VISIBLE_POSITION_ERROR == 0.01 and MAX_DRAWN_ANGLE_ERROR == pytest.approx(np.radians(10))


def test_frames_spread_evenly_from_first_to_last_sample():
    np.testing.assert_array_equal(frame_indices(301, 4), [0, 100, 200, 300])
    np.testing.assert_array_equal(frame_indices(3, 90), [0, 1, 2])
    with pytest.raises(ValueError, match="samples = 0 is not allowed: at least 1"):
        frame_indices(0)


def test_gif_has_one_frame_per_index_and_shows_motion(tmp_path):
    robot = PRRRobot.default()
    rate = 5_000.0
    result = simulate(robot, pd_controller(robot, rate), tr.paper(), SimSettings(control_rate=rate))
    written = write_animation(robot, result, tmp_path, frames=12)
    assert written[0] == tmp_path / GIF_NAME
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []  # no leftovers
    with Image.open(written[0]) as gif:
        assert gif.format == "GIF" and gif.n_frames == 12 and gif.size == (800, 400)
        first = np.asarray(gif.convert("RGB"), dtype=float)
        gif.seek(6)
        middle = np.asarray(gif.convert("RGB"), dtype=float)
    assert np.abs(first - middle).mean() > 0.5


@pytest.mark.skipif(
    not animation.writers.is_available("ffmpeg"), reason="ffmpeg is not installed: GIF only"
)
def test_mp4_is_written_too_when_ffmpeg_is_present(tmp_path):
    robot = PRRRobot.default()
    rate = 5_000.0
    result = simulate(robot, pd_controller(robot, rate), tr.paper(), SimSettings(control_rate=rate))
    written = write_animation(robot, result, tmp_path, frames=6)
    assert [path.name for path in written] == [GIF_NAME, MP4_NAME]
    assert written[1].read_bytes()[4:8] == b"ftyp"  # an MP4 container
