"""The figures of a sweep report: the error and the synchronization benefit against a swept
variable, each as medians with their interquartile range."""

from __future__ import annotations

from pathlib import Path

import matplotlib

# Reports are written without a display (sweep callbacks, CI): never pick an interactive
# backend.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402

from prr_experiments.io import write_figure  # noqa: E402
from prr_experiments.reports.analysis import quartiles  # noqa: E402
from prr_experiments.reports.columns import (  # noqa: E402
    CONTROLLER_COLUMN,
    HEADLINE,
    MAX_RATIOS,
    completed,
    config_key,
)
from prr_experiments.reports.render import Figure  # noqa: E402


def _axis_values(values: pd.Series) -> pd.Series:
    """Numbers when every value is one (a numeric axis), else the values as text."""
    numeric = pd.to_numeric(values, errors="coerce")
    return numeric if numeric.notna().all() else values.astype(str)


#: Horizontal shift between the series of one panel, as a fraction of the axis' extent, so
#: that their error bars do not hide each other.
DODGE = 0.012


def _plot_quartiles(axis, spread: pd.DataFrame, label: str, series: int, count: int) -> None:
    """The medians joined by a line, the interquartile range as error bars; series number
    ``series`` of ``count`` is shifted sideways a little (numeric axes only)."""
    median = spread["median"].to_numpy()
    x = spread.index.to_numpy()
    if pd.api.types.is_numeric_dtype(spread.index) and len(x) > 1:
        x = x + (series - (count - 1) / 2) * DODGE * float(np.ptp(x))
    axis.errorbar(
        x,
        median,
        yerr=[median - spread["q25"].to_numpy(), spread["q75"].to_numpy() - median],
        fmt="o-",
        capsize=4,
        label=label,
    )


def plot_against(
    frame: pd.DataFrame, pairs: pd.DataFrame, variable: str, report_dir: Path
) -> Figure:
    """Write ``against_<variable>.png`` into ``report_dir``.

    Left: the :data:`.columns.HEADLINE` of each controller at each value of ``variable``
    over the other swept variables, median and interquartile range. Right: the A-S / plain
    adaptive ratios of the maximum errors, median and interquartile range, if ``pairs`` is
    broken down by ``variable``.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per run.
    pairs : pandas.DataFrame
        :func:`.pairing.pair_controllers`.
    variable : str
        A ``cfg.*`` column.
    report_dir : pathlib.Path
        The report folder.

    Returns
    -------
    Figure
        The written file, relative to ``report_dir``.
    """
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    done = completed(frame).copy()
    label = config_key(variable)
    done["_x"] = _axis_values(done[variable])
    controllers = done.groupby(CONTROLLER_COLUMN)
    for series, (name, group) in enumerate(controllers):
        spread = quartiles(group[HEADLINE], group["_x"])
        _plot_quartiles(axes[0], spread, name, series, controllers.ngroups)
    axes[0].set_xlabel(label)
    axes[0].set_ylabel(HEADLINE)
    axes[0].grid(alpha=0.3)
    if done.empty:  # a legend of nothing is a matplotlib warning on the user's console
        axes[0].text(0.5, 0.5, "no run completed", ha="center", transform=axes[0].transAxes)
    else:
        axes[0].legend()
    if not pairs.empty and label in pairs:
        xs = _axis_values(pairs[label])
        for series, metric in enumerate(MAX_RATIOS):
            ratio = metric.removeprefix("ratio ")
            _plot_quartiles(axes[1], quartiles(pairs[metric], xs), ratio, series, len(MAX_RATIOS))
        axes[1].axhline(1.0, color="k", lw=0.8, ls=":")
        axes[1].set_title("A-S / plain adaptive, bars 25-75 % (below 1: A-S better)")
        axes[1].set_xlabel(label)
        axes[1].grid(alpha=0.3)
        axes[1].legend()
    else:
        axes[1].set_axis_off()
    axes[0].set_title("Position error RMS (median, bars: 25-75 %)")
    name = f"against_{label.replace('.', '_')}.png"
    write_figure(Path(report_dir) / name, figure)
    plt.close(figure)
    return Figure(name, f"Against {label}: median and interquartile range")
