"""The committed paper report is what the code produces now."""

import json
from pathlib import Path

import matplotlib
import numpy as np

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from prr_experiments.reports.paper import paper_numbers, render  # noqa: E402

REPORT = Path(__file__).resolve().parents[2] / "reports" / "paper"


def _flatten(tree, prefix=""):
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from _flatten(value, f"{prefix}{key}/")
    else:
        yield prefix, tree


def test_regenerated_numbers_match_the_committed_report():
    committed = json.loads((REPORT / "numbers.json").read_text())
    fresh, _ = paper_numbers()
    fresh = json.loads(json.dumps(fresh))
    committed_flat, fresh_flat = dict(_flatten(committed)), dict(_flatten(fresh))
    assert committed_flat.keys() == fresh_flat.keys()
    for key, value in committed_flat.items():
        np.testing.assert_allclose(fresh_flat[key], value, rtol=1e-6, atol=1e-9, err_msg=key)
    # The committed text is the rendering of those numbers, figures included.
    assert (REPORT / "report.md").read_text() == render(committed)
    images = {
        name: plt.imread(REPORT / "figures" / name)
        for name in ("fig2_pose.png", "fig3_pose_error.png", "fig4_torque.png")
    }
    for name, image in images.items():
        assert image.ndim == 3 and min(image.shape[:2]) > 300, name  # a real picture
        assert image[..., :3].std() > 0.05, name  # with content, not a blank canvas
    pictures = list(images.values())
    assert not any(np.array_equal(a, b) for i, a in enumerate(pictures) for b in pictures[i + 1 :])
