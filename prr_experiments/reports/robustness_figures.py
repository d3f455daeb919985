"""The figures of a robustness report: the heatmap of every comparison in every condition, forest
plots of the paired ratios (:mod:`.forest`) and each leg's tracking error over time in one
condition. Every figure is as wide as the page (:data:`.render.PAGE_WIDTH_IN`), its labels
:data:`.render.FIGURE_FONT_PT`."""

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
from prr_experiments.reports.forest import CONDITION as FOREST_CONDITION  # noqa: E402
from prr_experiments.reports.forest import plot_forest  # noqa: E402
from prr_experiments.reports.render import FIGURE_FONT_PT, PAGE_WIDTH_IN, Figure  # noqa: E402
from prr_experiments.reports.robustness_analysis import ComparisonResult  # noqa: E402
from prr_experiments.reports.robustness_load import (  # noqa: E402
    ARM,
    CONDITION,
    COUPLING,
    DEFAULT_PD,
    HEADLINE,
    Comparison,
)

#: The heatmap's colour limit never closes in below this ratio (a 2 % change), so a study of
#: tiny differences is not painted as large ones.
SMALLEST_LIMIT = 1.02
#: Ratios the heatmap's colour bar is labelled with, where inside its limits.
RATIO_TICKS = (0.25, 0.5, 0.67, 0.8, 0.9, 0.95, 0.98, 1.0, 1.02, 1.05, 1.1, 1.25, 1.5, 2.0, 4.0)


def short_label(comparison: Comparison) -> str:
    """A heatmap column: ``<a> / diagonal`` for a law against its diagonal partner, else the
    comparison's label."""
    return f"{comparison.a} / diagonal" if comparison.question == COUPLING else comparison.label


def median_log_ratios(
    results: dict[Comparison, ComparisonResult], order: list[str], metric: str = HEADLINE
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per condition of ``order`` (rows) and :func:`plotted` comparison (columns, by
    :func:`short_label`): ``log(median ratio)``, and whether its interval excludes 1."""
    logs, differs = {}, {}
    for comparison in plotted(list(results)):
        summary = results[comparison].summaries[metric].set_index(CONDITION).reindex(order)
        with np.errstate(divide="ignore", invalid="ignore"):
            logs[short_label(comparison)] = np.log(summary["median_ratio"].to_numpy(float))
        differs[short_label(comparison)] = summary["differs"].eq(True).to_numpy()
    return pd.DataFrame(logs, index=order), pd.DataFrame(differs, index=order)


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
    question: str = COUPLING,
) -> Figure | None:
    """Write the forest plot of ``metric`` (one panel per :func:`plotted` comparison of
    ``question``, one row per condition of ``order``) to ``report_dir / name``; None when no
    such comparison has it."""
    panels = {
        c.label: results[c].summaries[metric].rename(columns={CONDITION: FOREST_CONDITION})
        for c in plotted(list(results))
        if metric in results[c].summaries and c.question == question
    }
    return plot_forest(panels, order, report_dir, name, metric) if panels else None


def colour_bar_ticks(limit: float, count: int = 7) -> list[float]:
    """The ratios of :data:`RATIO_TICKS` inside ``exp(+-limit)``, thinned to about ``count``
    evenly spread on the log scale (1 always among them)."""
    inside = [r for r in RATIO_TICKS if abs(np.log(r)) <= limit]
    spacing = 2 * limit / count
    kept = [1.0]
    for ratio in sorted(inside, key=lambda r: abs(np.log(r))):
        if all(abs(np.log(ratio) - np.log(k)) >= spacing for k in kept):
            kept.append(ratio)
    return sorted(kept)


def heatmap_figure(
    results: dict[Comparison, ComparisonResult],
    order: list[str],
    report_dir: Path,
    metric: str = HEADLINE,
    name: str = "heatmap.png",
) -> Figure:
    """Write the heatmap of conditions (rows) x comparisons (columns) to ``report_dir / name``:
    colour the median log paired ratio of ``metric`` on a diverging map centred on 1 with
    symmetric limits (blue: the first arm better), a dot where the interval excludes 1."""
    logs, differs = median_log_ratios(results, order, metric)
    finite = np.abs(logs.to_numpy())[np.isfinite(logs.to_numpy())]
    limit = max(float(finite.max(initial=0.0)), np.log(SMALLEST_LIMIT))
    height = 1.6 + 0.22 * len(order) + 0.07 * max(len(c) for c in logs.columns)
    figure, ax = plt.subplots(figsize=(PAGE_WIDTH_IN, height), layout="constrained")
    image = ax.imshow(logs.to_numpy(), cmap="RdBu_r", vmin=-limit, vmax=limit, aspect="auto")
    rows, columns = np.nonzero(differs.to_numpy() & np.isfinite(logs.to_numpy()))
    # Black with a white rim: seen on the palest and on the darkest cells.
    ax.scatter(columns, rows, s=14, c="black", edgecolors="white", linewidths=0.6)
    ax.set_xticks(range(len(logs.columns)), labels=logs.columns, rotation=90)
    ax.set_yticks(range(len(order)), labels=order)
    ax.tick_params(labelsize=FIGURE_FONT_PT)
    ticks = colour_bar_ticks(limit)
    bar = figure.colorbar(image, ax=ax, ticks=np.log(ticks), extend="neither", shrink=0.6)
    bar.ax.set_yticklabels([f"{r:g}" for r in ticks], fontsize=FIGURE_FONT_PT)
    bar.set_label(f"median paired ratio of {metric}", fontsize=FIGURE_FONT_PT)
    write_figure(report_dir / name, figure)
    plt.close(figure)
    return Figure(
        name,
        f"Heatmap: per held-out condition (row) and comparison (column), the median paired ratio "
        f"of {metric} (colour, log scale centred on 1: blue, the first arm has the smaller "
        "error); a dot where its 95 % bootstrap interval over robots excludes 1; white, "
        "undefined. Comparisons against PD at default gains are in the tables only.",
    )


def overall_forest(
    results: dict[Comparison, ComparisonResult], report_dir: Path, metric: str = HEADLINE
) -> Figure | None:
    """The forest plot of each :func:`plotted` comparison's overall answer (one row each):
    ``exp(IQM)`` and its two-level interval; None when no comparison has ``metric``."""
    chosen = [c for c in plotted(list(results)) if metric in results[c].overall]
    if not chosen:
        return None
    rows = []
    for comparison in chosen:
        stats = results[comparison].overall[metric]
        rows.append(
            {
                FOREST_CONDITION: comparison.label,
                "median_ratio": stats.typical_ratio,
                "ci_low": stats.low,
                "ci_high": stats.high,
                "differs": stats.differs,
            }
        )
    labels = [c.label for c in chosen]
    return plot_forest(
        {"all conditions and robots": pd.DataFrame(rows)},
        labels,
        report_dir,
        "forest-overall.png",
        metric,
        x_label="typical paired ratio exp(IQM) (below 1: first better)",
        what="per comparison, the typical paired ratio exp(IQM) over all robots of all conditions",
    )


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
    figure, axes = plt.subplots(
        1, 3, figsize=(PAGE_WIDTH_IN, 3.2), sharey=True, layout="constrained"
    )
    for leg, axis in enumerate(axes):
        for arm in arms:
            if arm in series:
                frame = series[arm]
                axis.plot(frame["t"], frame[f"e{leg + 1}"] * 1e3, label=arm, linewidth=1.0)
        axis.set_title(f"leg {leg + 1}", fontsize=FIGURE_FONT_PT)
        axis.set_xlabel("t (s)", fontsize=FIGURE_FONT_PT)
        axis.tick_params(labelsize=FIGURE_FONT_PT)
        axis.grid(alpha=0.3)
    axes[0].set_ylabel("tracking error e_i (mm)", fontsize=FIGURE_FONT_PT)
    axes[0].legend(fontsize=FIGURE_FONT_PT)
    name = f"legs-{condition}.png"
    write_figure(report_dir / name, figure)
    plt.close(figure)
    return Figure(name, f"each leg's tracking error in {condition} (replicate 0)")
