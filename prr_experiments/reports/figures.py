"""The figures of a sweep report: the error and the synchronization benefit against a swept
variable."""

from __future__ import annotations

from pathlib import Path

import matplotlib

# Reports are written without a display (sweep callbacks, CI): never pick an interactive
# backend.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from prr_experiments.io import write_figure  # noqa: E402
from prr_experiments.reports.analysis import (  # noqa: E402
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


def plot_against(
    frame: pd.DataFrame, pairs: pd.DataFrame, variable: str, report_dir: Path
) -> Figure:
    """Write ``against_<variable>.png`` into ``report_dir``.

    Left: the median :data:`.analysis.HEADLINE` of each controller at each value of
    ``variable`` (median over the other swept variables). Right: the median A-S / plain
    adaptive ratios of the maximum errors, if ``pairs`` is broken down by ``variable``.

    Parameters
    ----------
    frame : pandas.DataFrame
        One row per run.
    pairs : pandas.DataFrame
        :func:`.analysis.pair_controllers`.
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
    for name, group in done.groupby(CONTROLLER_COLUMN):
        medians = group.groupby("_x")[HEADLINE].median()
        axes[0].plot(medians.index, medians.to_numpy(), "o-", label=name)
    axes[0].set_xlabel(label)
    axes[0].set_ylabel(f"median {HEADLINE}")
    axes[0].grid(alpha=0.3)
    axes[0].legend()
    if not pairs.empty and label in pairs:
        xs = _axis_values(pairs[label])
        for metric in MAX_RATIOS:
            medians = pairs.assign(_x=xs).groupby("_x")[metric].median()
            axes[1].plot(
                medians.index, medians.to_numpy(), "o-", label=metric.removeprefix("ratio ")
            )
        axes[1].axhline(1.0, color="k", lw=0.8, ls=":")
        axes[1].set_title("A-S / plain adaptive (below 1: A-S better)")
        axes[1].set_xlabel(label)
        axes[1].grid(alpha=0.3)
        axes[1].legend()
    else:
        axes[1].set_axis_off()
    axes[0].set_title("Position error RMS (median over the rest)")
    name = f"against_{label.replace('.', '_')}.png"
    write_figure(Path(report_dir) / name, figure)
    plt.close(figure)
    return Figure(name)
