"""The forest plot of paired comparisons: one row per condition, one panel per comparison
(A-S / plain adaptive, A-S / matched adaptive, A-S / PD, ...), the median paired ratio as a
point, its 95 % interval as a bar, a line at 1 (no difference) on a log-scaled ratio axis.

The figure is as wide as the report's page (:data:`.render.PAGE_WIDTH_IN`), at most
:data:`COLUMNS` panels a row, every label :data:`.render.FIGURE_FONT_PT`: readable at the page's
width. The bars and their caps are drawn over the point, so an interval narrower than the
point still shows (its caps across the point). Drawn from :func:`.statistics.ratio_summary`
frames; no statistics are computed here.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path

import matplotlib

# Reports are written without a display (sweep callbacks, CI): never pick an interactive
# backend.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402
from matplotlib.ticker import Formatter, FuncFormatter, LogLocator  # noqa: E402

from prr_experiments.io import write_figure  # noqa: E402
from prr_experiments.reports.render import FIGURE_FONT_PT, PAGE_WIDTH_IN, Figure  # noqa: E402

#: Colour of a row whose interval excludes 1 (a difference), and of the others.
DIFFERS_COLOUR = "tab:red"
SAME_COLOUR = "tab:gray"
PLAIN = FuncFormatter(lambda value, _: f"{value:g}")


class NarrowRangeLabels(Formatter):
    """The minor ticks' labels (0.6, 0.7, ... on a log axis) when the axis spans less than a
    factor of 4, where the 1-2-5 major ticks alone would leave only "1" to read values by."""

    def __call__(self, value, pos=None):
        low, high = sorted(self.axis.get_view_interval())
        return f"{value:g}" if low > 0 and high / low < 4 else ""


#: The column of a summary frame that names its condition (one label per row).
CONDITION = "condition"
#: Panels a row: each keeps about 2 in of the page's width for its ratio axis.
COLUMNS = 3
#: What the caption says of the narrowest intervals.
NARROW = (
    "An interval narrower than the point shows as its two caps drawn across the point (many "
    "are: a condition's robots can agree closely)."
)


def with_condition_label(summary: pd.DataFrame, columns: Sequence[str]) -> pd.DataFrame:
    """``summary`` with a :data:`CONDITION` column: its condition columns as one label,
    ``key=value`` joined by ``", "`` (``cfg.`` dropped: ``disturbance.name=step``).

    Parameters
    ----------
    summary : pandas.DataFrame
        A :func:`.statistics.ratio_summary` frame.
    columns : sequence of str
        Its condition columns.
    """
    labels = summary[list(columns)].apply(
        lambda row: ", ".join(f"{key.removeprefix('cfg.')}={row[key]}" for key in columns),
        axis=1,
    )
    return summary.assign(**{CONDITION: labels.astype(str) if len(summary) else []})


def _not_available(ax: plt.Axes, y: float) -> None:
    ax.text(1.0, y, "n/a", ha="center", va="center", fontsize=FIGURE_FONT_PT, color=SAME_COLOUR)


def _draw_row(ax: plt.Axes, y: float, row: pd.Series) -> None:
    """One condition of a panel: its median ratio and interval, or ``n/a`` when undefined."""
    median, low, high = row["median_ratio"], row["ci_low"], row["ci_high"]
    if not (isinstance(median, float) and math.isfinite(median) and median > 0):
        _not_available(ax, y)
        return
    differs = bool(row["differs"])
    has_interval = math.isfinite(low) and math.isfinite(high)
    drawn = ax.errorbar(
        [median],
        [y],
        xerr=[[median - low], [high - median]] if has_interval else None,
        fmt="o",
        markersize=5,
        mfc=DIFFERS_COLOUR if differs else "white",
        color=DIFFERS_COLOUR if differs else SAME_COLOUR,
        capsize=4,
        elinewidth=1.2,
        label=row[CONDITION],
    )
    point, caps, bars = drawn.lines
    # Bar and caps over the point: an interval narrower than the point is its caps across it.
    for artist in (*caps, *bars):
        artist.set_zorder(point.get_zorder() + 1)


def _style_panel(ax: plt.Axes, title: str) -> None:
    ax.axvline(1.0, color="k", lw=0.8, ls=":")
    ax.set_xscale("log")
    # Ratios as plain numbers at 1, 2, 5 per decade (0.5, 1, 2), not powers of ten.
    ax.xaxis.set_major_locator(LogLocator(subs=(1.0, 2.0, 5.0)))
    ax.xaxis.set_major_formatter(PLAIN)
    ax.xaxis.set_minor_formatter(NarrowRangeLabels())
    ax.set_title(title, fontsize=FIGURE_FONT_PT)
    ax.tick_params(which="both", labelsize=FIGURE_FONT_PT, labelbottom=True)
    ax.grid(axis="x", which="both", alpha=0.3)


def forest_axes(
    figure: plt.Figure,
    comparisons: Mapping[str, pd.DataFrame],
    conditions: Sequence[str],
    x_label: str = "median paired ratio (below 1: first better)",
) -> list[plt.Axes]:
    """Draw the panels of the forest plot into ``figure``, :data:`COLUMNS` a row.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        An empty figure.
    comparisons : mapping of str to pandas.DataFrame
        Panel title (e.g. ``"A-S / plain adaptive"``) to its summary: one row per condition
        with :data:`CONDITION` (the row's label) and ``median_ratio``, ``ci_low``,
        ``ci_high``, ``differs`` (as :func:`.statistics.ratio_summary` makes them, with the
        condition columns joined into one label). Conditions missing from a panel, or with
        an undefined ratio, are left empty there and say ``n/a``.
    conditions : sequence of str
        The rows, top to bottom; shared by every panel.
    x_label : str
        The ratio axis' label, under the bottom row of panels.

    Returns
    -------
    list of matplotlib.axes.Axes
        One per comparison, in the mapping's order. Each has one ``errorbar`` container per
        drawn condition, labelled with the condition, its y position the condition's row.

    Raises
    ------
    ValueError
        If there is no comparison or no condition, a label repeats, or a summary names a
        condition that is not in ``conditions``.
    """
    if not comparisons or not conditions:
        raise ValueError(
            f"a forest plot needs at least one comparison and one condition, not "
            f"{len(comparisons)} and {len(conditions)}"
        )
    if len(set(conditions)) != len(conditions):
        raise ValueError(f"conditions = {list(conditions)} is not allowed: a label repeats")
    rows = {label: index for index, label in enumerate(conditions)}
    # One ratio scale for every panel: the comparisons read against each other.
    columns = min(COLUMNS, len(comparisons))
    grid = figure.subplots(
        -(-len(comparisons) // columns), columns, sharex=True, sharey=True, squeeze=False
    )
    for spare in grid.flat[len(comparisons) :]:
        spare.remove()
    axes = grid.flat[: len(comparisons)]
    for ax, (title, summary) in zip(axes, comparisons.items(), strict=True):
        unknown = sorted(set(summary[CONDITION]) - set(rows))
        if unknown:
            raise ValueError(
                f"comparison {title!r} has conditions {unknown} that are not rows of the plot; "
                f"rows: {list(conditions)}"
            )
        for _, row in summary.iterrows():
            _draw_row(ax, rows[row[CONDITION]], row)
        for missing in set(rows) - set(summary[CONDITION]):
            _not_available(ax, rows[missing])
        _style_panel(ax, title)
    first = axes[0]
    first.set_yticks(range(len(conditions)), labels=list(conditions))
    first.set_ylim(len(conditions) - 0.5, -0.5)  # the first condition at the top
    for ax in grid[-1, :columns]:
        if ax in axes:
            ax.set_xlabel(x_label, fontsize=FIGURE_FONT_PT)
    return list(axes)


def plot_forest(
    comparisons: Mapping[str, pd.DataFrame],
    conditions: Sequence[str],
    report_dir: Path,
    name: str = "forest.png",
    metric: str | None = None,
    x_label: str = "median paired ratio (below 1: first better)",
    what: str = "per condition, the median paired ratio",
) -> Figure:
    """Write the forest plot to ``report_dir / name``, :data:`.render.PAGE_WIDTH_IN` wide.

    Parameters
    ----------
    comparisons, conditions, x_label
        As :func:`forest_axes`.
    report_dir : pathlib.Path
        The report folder.
    name : str
        The PNG file name.
    metric : str or None
        The metric compared, shown in the title.
    what : str
        What a point is, for the caption.

    Returns
    -------
    Figure
        The written file, relative to ``report_dir``, with a caption that says how to read it.
    """
    rows = -(-len(comparisons) // COLUMNS)
    height = rows * (0.9 + 0.22 * len(conditions)) + 0.4
    figure = plt.figure(figsize=(PAGE_WIDTH_IN, height), layout="constrained")
    forest_axes(figure, comparisons, conditions, x_label)
    figure.suptitle(
        (f"{metric}: " if metric else "") + "95 % bootstrap interval; filled red: excludes 1",
        fontsize=FIGURE_FONT_PT,
    )
    write_figure(Path(report_dir) / name, figure)
    plt.close(figure)
    caption = (
        f"Forest plot: {what} (point) and its 95 % bootstrap interval (bar); below 1 the first "
        f"controller has the smaller error; filled red rows differ (the interval excludes 1). "
        f"{NARROW}"
    )
    return Figure(name, caption)
