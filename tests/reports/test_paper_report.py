"""The committed paper report is what the code produces now."""

import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from PIL import Image  # noqa: E402

from prr_experiments.cli.paper_report import run_case  # noqa: E402
from prr_experiments.reports.paper import paper_numbers  # noqa: E402
from prr_experiments.reports.paper_sections import render, render_page  # noqa: E402

REPORT = Path(__file__).resolve().parents[2] / "reports" / "paper"


def _flatten(tree, prefix=""):
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from _flatten(value, f"{prefix}{key}/")
    else:
        yield prefix, tree


def test_regenerated_numbers_match_the_committed_report():
    committed = json.loads((REPORT / "numbers.json").read_text())
    fresh, _ = paper_numbers(run_case)
    fresh = json.loads(json.dumps(fresh))
    committed_flat, fresh_flat = dict(_flatten(committed)), dict(_flatten(fresh))
    assert committed_flat.keys() == fresh_flat.keys()
    for key, value in committed_flat.items():
        np.testing.assert_allclose(fresh_flat[key], value, rtol=1e-6, atol=1e-9, err_msg=key)
    # The committed text is the rendering of those numbers, figures included, and the page is
    # the same content with the committed figures inlined.
    assert (REPORT / "report.md").read_text() == render(committed)
    assert (REPORT / "report.html").read_text() == render_page(committed, REPORT)
    images = {
        name: plt.imread(REPORT / "figures" / name)
        for name in ("fig2_pose.png", "fig3_pose_error.png", "fig4_torque.png")
    }
    for name, image in images.items():
        assert image.ndim == 3 and min(image.shape[:2]) > 300, name  # a real picture
        assert image[..., :3].std() > 0.05, name  # with content, not a blank canvas
    pictures = list(images.values())
    assert not any(np.array_equal(a, b) for i, a in enumerate(pictures) for b in pictures[i + 1 :])


def test_committed_animation_is_a_moving_picture_under_3_mb():
    path = REPORT / "figures" / "mechanism.gif"
    assert path.stat().st_size < 3e6
    with Image.open(path) as gif:
        assert gif.format == "GIF" and gif.n_frames >= 30
        first = np.asarray(gif.convert("RGB"), dtype=float)
        gif.seek(gif.n_frames // 2)
        middle = np.asarray(gif.convert("RGB"), dtype=float)
    # The mechanism moves between the first frame and the middle one.
    assert np.abs(first - middle).mean() > 0.5
    assert "figures/mechanism.gif" in (REPORT / "report.md").read_text()
