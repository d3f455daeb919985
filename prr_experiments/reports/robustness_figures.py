"""The figures of a robustness report: forest plots of the paired ratios (:mod:`.forest`) and
each leg's tracking error over time in one condition."""

from __future__ import annotations

from pathlib import Path

import matplotlib

# Reports are written without a display (sweep callbacks, CI): never pick an interactive
# backend.
matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pandas as pd  # noqa: E402

from prr_experiments.io import write_figure  # noqa: E402
from prr_experiments.reports.forest import CONDITION as FOREST_CONDITION  # noqa: E402
from prr_experiments.reports.forest import plot_forest  # noqa: E402
from prr_experiments.reports.render import Figure  # noqa: E402
from prr_experiments.reports.robustness_analysis import ComparisonResult  # noqa: E402
from prr_experiments.reports.robustness_load import (  # noqa: E402
    ARM,
    CONDITION,
    DEFAULT_PD,
    Comparison,
)


def plotted(found: list[Comparison]) -> list[Comparison]:
    """The comparisons a forest plot shows: all but those against PD at its default gains."""
    # PD at its untuned default gains is 5-200x worse than A-S: on the shared ratio axis it
    # would flatten every other panel, so it is in the tables only.
    return [c for c in found if c.b != DEFAULT_PD] or found


def forest_figure(
    results: dict[Comparison, ComparisonResult],
    metric: str,
    order: list[str],
    report_dir: Path,
    name: str,
) -> Figure | None:
    """Write the forest plot of ``metric`` (one panel per :func:`plotted` comparison, one row
    per condition of ``order``) to ``report_dir / name``; None when no comparison has it."""
    panels = {
        c.label: results[c].summaries[metric].rename(columns={CONDITION: FOREST_CONDITION})
        for c in plotted(list(results))
        if metric in results[c].summaries
    }
    return plot_forest(panels, order, report_dir, name, metric) if panels else None


def leg_error_figure(
    runs: pd.DataFrame, condition: str, arms: list[str], report_dir: Path
) -> Figure | None:
    """Each leg's tracking error over time in ``condition`` under ``arms`` (replicate 0), from
    the runs' ``timeseries.parquet``, written to ``legs-<condition>.png``; None when fewer than
    two of the arms kept a time series there."""
    chosen = runs[(runs[CONDITION] == condition) & runs[ARM].isin(arms)]
    series = {}
    for _, run in chosen.iterrows():
        path = Path(run["run_dir"]) / "timeseries.parquet"
        if path.exists():
            series[run[ARM]] = pd.read_parquet(path)
    if len(series) < 2:
        return None
    figure, axes = plt.subplots(1, 3, figsize=(12, 3.4), sharey=True, layout="constrained")
    for leg, axis in enumerate(axes):
        for arm in arms:
            if arm in series:
                frame = series[arm]
                axis.plot(frame["t"], frame[f"e{leg + 1}"] * 1e3, label=arm, linewidth=1.0)
        axis.set_title(f"leg {leg + 1}")
        axis.set_xlabel("t (s)")
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("tracking error e_i (mm)")
    axes[0].legend(fontsize=8)
    name = f"legs-{condition}.png"
    write_figure(report_dir / name, figure)
    plt.close(figure)
    return Figure(name, f"each leg's tracking error in {condition} (replicate 0)")
