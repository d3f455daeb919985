import math

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest
from matplotlib.container import ErrorbarContainer
from matplotlib.text import Text
from PIL import Image

from prr_experiments.reports.forest import (
    COLUMNS,
    CONDITION,
    DIFFERS_COLOUR,
    forest_axes,
    plot_forest,
    with_condition_label,
)
from prr_experiments.reports.render import FIGURE_FONT_PT, displayed_points

CONDITIONS = ["nominal", "step leg 1", "lugre unequal", "delay 1 sample"]


def _summary(rows):
    return pd.DataFrame(rows, columns=[CONDITION, "median_ratio", "ci_low", "ci_high", "differs"])


COMPARISONS = {
    "A-S / adaptive": _summary(
        [
            # Not in the plot's order: rows are placed by label.
            ("step leg 1", 0.7, 0.6, 0.8, True),
            ("nominal", 0.97, 0.9, 1.05, False),
            ("lugre unequal", 1.3, 1.1, 1.6, True),
            ("delay 1 sample", 1.0, math.nan, math.nan, False),
        ]
    ),
    "A-S / PD": _summary(
        [
            ("nominal", 2.0, 1.5, 2.5, True),
            ("step leg 1", math.nan, math.nan, math.nan, False),
            ("lugre unequal", 0.9, 0.7, 1.2, False),
        ]
    ),
}


def _bars(ax):
    return [c for c in ax.containers if isinstance(c, ErrorbarContainer)]


def test_one_row_per_condition_in_order_with_intervals_and_marks():
    figure = plt.figure()
    left, right = forest_axes(figure, COMPARISONS, CONDITIONS)
    assert [t.get_text() for t in left.get_yticklabels()] == CONDITIONS
    assert left.get_ylim() == (3.5, -0.5)  # the first condition at the top
    for ax, title in zip((left, right), COMPARISONS, strict=True):
        assert ax.get_title() == title and ax.get_xscale() == "log"
        assert any(np.allclose(line.get_xdata(), 1.0) for line in ax.get_lines())
    # Each drawn row: its point at (median, row) and its bar from ci_low to ci_high.
    drawn = {c.get_label(): c for c in _bars(left)}
    assert sorted(drawn) == sorted(CONDITIONS)
    step = drawn["step leg 1"]
    point = step.lines[0]
    assert (point.get_xdata()[0], point.get_ydata()[0]) == (0.7, 1)
    (segment,) = step.lines[2][0].get_segments()
    assert np.allclose(segment, [[0.6, 1], [0.8, 1]])
    assert point.get_markerfacecolor() == DIFFERS_COLOUR
    assert drawn["nominal"].lines[0].get_markerfacecolor() == "white"
    assert drawn["delay 1 sample"].has_xerr is False  # no interval: the point alone
    # The PD panel draws 2 rows; its undefined and missing rows say n/a.
    assert sorted(c.get_label() for c in _bars(right)) == ["lugre unequal", "nominal"]
    na_rows = sorted(t.get_position()[1] for t in right.texts if t.get_text() == "n/a")
    assert na_rows == [1, 3]
    plt.close(figure)


def test_writes_a_png(tmp_path):
    figure = plot_forest(COMPARISONS, CONDITIONS, tmp_path, metric="position_err_rms_mm")
    assert figure.path == "forest.png" and "95 %" in figure.caption
    assert (tmp_path / "forest.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_refuses_conditions_that_are_not_rows():
    with pytest.raises(ValueError, match=r"'A-S / PD' has conditions \['nominal'\] that are not"):
        forest_axes(plt.figure(), {"A-S / PD": COMPARISONS["A-S / PD"].iloc[:1]}, ["other"])
    with pytest.raises(ValueError, match="a label repeats"):
        forest_axes(plt.figure(), COMPARISONS, ["nominal", "nominal"])
    plt.close("all")


def test_condition_label_from_columns():
    summary = pd.DataFrame({"cfg.disturbance.name": ["step"], "cfg.payload.mass": [0.5]})
    labelled = with_condition_label(summary, ["cfg.disturbance.name", "cfg.payload.mass"])
    assert labelled[CONDITION].tolist() == ["disturbance.name=step, payload.mass=0.5"]


def test_draws_what_ratio_summary_computes(tmp_path):
    from prr_experiments.reports.statistics import ratio_summary

    rng = np.random.default_rng(5)
    pairs = pd.DataFrame(
        {"cfg.disturbance.name": np.repeat(["none", "step", "single"], [20, 20, 1])}
    )
    pairs["err_b"] = rng.lognormal(0.0, 0.3, len(pairs))
    pairs["err_a"] = pairs["err_b"] * rng.lognormal(0.0, 0.2, len(pairs))
    pairs.loc[pairs["cfg.disturbance.name"] == "step", "err_a"] *= 0.5
    summary = with_condition_label(
        ratio_summary(pairs, "err", ["cfg.disturbance.name"]), ["cfg.disturbance.name"]
    )
    labels = summary[CONDITION].tolist()
    figure = plt.figure()
    (ax,) = forest_axes(figure, {"A / B": summary}, labels)
    drawn = {c.get_label(): c for c in _bars(ax)}
    step = summary.set_index(CONDITION).loc["disturbance.name=step"]
    assert (
        step["differs"]
        and drawn["disturbance.name=step"].lines[0].get_xdata()[0] == (step["median_ratio"])
    )
    (segment,) = drawn["disturbance.name=step"].lines[2][0].get_segments()
    assert np.allclose(segment[:, 0], [step["ci_low"], step["ci_high"]])
    assert drawn["disturbance.name=single"].has_xerr is False  # one pair: no interval
    plt.close(figure)


def test_labels_are_at_least_9_pt_at_the_pages_width(tmp_path):
    # Six panels (two rows) of long condition labels: the PNG as written, shown on the page
    # (shrunk to its width when wider), has every label at 9 pt or more.
    long = [f"multisine_noise_leg{i}_unequal_lugre" for i in range(24)]
    panels = {
        f"cross_coupled_tuned / diagonal {i}": _summary(
            [(label, 0.9, 0.8, 1.0, i % 2 == 0) for label in long]
        )
        for i in range(6)
    }
    plot_forest(panels, long, tmp_path, "wide.png", "position_err_rms_mm")
    with Image.open(tmp_path / "wide.png") as image:
        width, dpi = image.size[0], image.info["dpi"][0]
    assert displayed_points(FIGURE_FONT_PT, width, dpi) >= 9.0
    figure = plt.figure(figsize=(8, 12))
    axes = forest_axes(figure, panels, long)
    sizes = {t.get_fontsize() for t in figure.findobj(Text) if t.get_text()}
    assert min(sizes) >= FIGURE_FONT_PT
    assert len({ax.get_position().y0 for ax in axes}) == len(panels) // COLUMNS
    plt.close(figure)


def test_an_interval_narrower_than_its_point_still_shows():
    # A zero-width interval: its bar and caps are drawn over the point, at the median.
    figure = plt.figure()
    (ax,) = forest_axes(
        figure, {"A / B": _summary([("nominal", 0.9, 0.9, 0.9, False)])}, ["nominal"]
    )
    (drawn,) = _bars(ax)
    point, caps, bars = drawn.lines
    assert caps and all(cap.get_zorder() > point.get_zorder() for cap in caps)
    assert all(bar.get_zorder() > point.get_zorder() for bar in bars)
    assert all(np.allclose(cap.get_xdata(), 0.9) for cap in caps)
    plt.close(figure)
