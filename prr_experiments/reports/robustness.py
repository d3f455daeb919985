"""The robustness study's report (SPEC 14, issue 13): where the synchronization error helps.

A study sweep labels each run with its condition (``study.condition``, ``study.split``,
``study.description``) and its controller arm (``study.arm``). Each A-S arm ``as_<g>`` is
compared with the arms of the same gains ``<g>``: plain adaptive (``adaptive_<g>``, the A-S law
with the synchronization term off), the gain-matched plain adaptive (``matched_<g>``, A-S's
``e_dot`` and ``e`` gains without the coupling term) and PD (``pd_<g>``, or ``pd_default``).
Replicates are paired by condition and seed (:mod:`.statistics`); per condition the report
gives the median paired ratio A-S / partner with its 95 % bootstrap interval, the probability
of improvement and the IQM, and calls a difference only where the interval excludes 1.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from prr_experiments.io import write_atomic, write_figure, write_parquet
from prr_experiments.reports.analysis import paired_interval, surviving_fraction
from prr_experiments.reports.forest import plot_forest
from prr_experiments.reports.load import collect
from prr_experiments.reports.render import (
    Figure,
    Section,
    render_html,
    render_markdown,
)
from prr_experiments.reports.replicates import replicate_rows
from prr_experiments.reports.statistics import (
    pair_replicates,
    ratio_summary,
)

ARM = "cfg.study.arm"
CONDITION = "cfg.study.condition"
DESCRIPTION = "cfg.study.description"
SPLIT = "cfg.study.split"

#: The metrics compared: (column, what it measures, unit).
METRICS = (
    ("position_err_rms_mm", "task-space position error, RMS", "mm"),
    ("tracking_err_rms_mm", "joint-space tracking error e, RMS", "mm"),
    ("sync_err_rms_mm_s", "synchronization error eps, RMS", "mm/s"),
    ("phi_err_rms_deg", "orientation error, RMS", "deg"),
    (
        "control_effort_N2m2s",
        "control effort, integral of the squared torques",
        "N^2 m^2 s",
    ),
    (
        "torque_chatter_rms_Nm",
        "torque chattering, RMS of the sample-to-sample change",
        "N*m",
    ),
)
HEADLINE = METRICS[0][0]
#: Partner arm prefixes, in the order of the report's columns.
PARTNERS = (
    ("adaptive", "plain adaptive"),
    ("matched", "matched adaptive"),
    ("pd", "PD"),
)


class StudyError(ValueError):
    """A sweep that is not a study (no ``study.arm`` labels, or no A-S arm)."""


@dataclass(frozen=True)
class Comparison:
    """A-S arm ``a`` against arm ``b``."""

    a: str
    b: str
    partner: str  # "plain adaptive", "matched adaptive" or "PD"

    @property
    def label(self) -> str:
        return f"{self.a} / {self.b}"


def comparisons(arms: list[str]) -> list[Comparison]:
    """Every A-S arm ``as_<g>`` against the partners of its gains present in ``arms``."""
    found = []
    for arm in arms:
        if not arm.startswith("as_"):
            continue
        gains = arm.removeprefix("as_")
        for prefix, partner in PARTNERS:
            candidates = [f"{prefix}_{gains}"] + (["pd_default"] if prefix == "pd" else [])
            match = next((c for c in candidates if c in arms), None)
            if match is not None:
                found.append(Comparison(arm, match, partner))
    return found


def study_rows(sweep_dir: Path) -> tuple[pd.DataFrame, pd.DataFrame]:
    """The runs of a study sweep and one row per replicate (with the study labels)."""
    runs = collect(Path(sweep_dir)).runs
    if ARM not in runs or runs[ARM].isna().all():
        raise StudyError(f"{sweep_dir} is not a study sweep: its runs have no study.arm")
    return runs, replicate_rows(runs)


def compare(rows: pd.DataFrame, comparison: Comparison, metrics=METRICS) -> dict:
    """Per-condition ratio summaries of ``comparison`` for each metric, and the excluded
    pairs."""
    names = [m for m, _, _ in metrics if m in rows]
    paired = pair_replicates(
        rows, rows[ARM] == comparison.a, rows[ARM] == comparison.b, [CONDITION], names
    )
    summaries = {m: ratio_summary(paired.pairs, m, [CONDITION]) for m in names}
    return {"summaries": summaries, "excluded": paired.excluded, "pairs": paired.pairs}


def _interval(row) -> str:
    if not np.isfinite(row["median_ratio"]):
        return "-"
    text = f"{row['median_ratio']:.3f} [{row['ci_low']:.3f}, {row['ci_high']:.3f}]"
    if row["differs"]:
        text += " *"
    return text


def condition_table(results: dict, metric: str, order: list[str]) -> pd.DataFrame:
    """One row per condition; per comparison its ratio [95 % interval] (``*``: the interval
    excludes 1) and the probability that A-S is better in a pair."""
    table = pd.DataFrame({"condition": order})
    for comparison, result in results.items():
        summary = result["summaries"][metric].set_index(CONDITION)
        cells, chances = [], []
        for condition in order:
            if condition in summary.index:
                row = summary.loc[condition]
                cells.append(_interval(row))
                chances.append(row["p_improvement"])
            else:
                cells.append("-")
                chances.append(np.nan)
        table[comparison.label] = cells
        table[f"P(A-S better), {comparison.label}"] = chances
    return table


def tally(summary: pd.DataFrame) -> dict:
    """How many conditions A-S is better, worse and not different in, and the median and range
    of the per-condition median ratios."""
    defined = summary[np.isfinite(summary["median_ratio"])]
    better = defined["differs"] & (defined["ci_high"] < 1.0)
    worse = defined["differs"] & (defined["ci_low"] > 1.0)
    return {
        "conditions": len(defined),
        "better": int(better.sum()),
        "worse": int(worse.sum()),
        "same": int(len(defined) - better.sum() - worse.sum()),
        "median": float(defined["median_ratio"].median()) if len(defined) else np.nan,
        "low": float(defined["median_ratio"].min()) if len(defined) else np.nan,
        "high": float(defined["median_ratio"].max()) if len(defined) else np.nan,
        "best": defined[better].nsmallest(2, "median_ratio"),
        "worst": defined[worse].nlargest(2, "median_ratio"),
    }


def _percent(ratio: float) -> str:
    return f"{(ratio - 1.0) * 100:+.1f} %"


def _extreme(frame: pd.DataFrame) -> str:
    return ", ".join(
        f"{row[CONDITION]} ({_percent(row['median_ratio'])}, 95 % interval "
        f"{_percent(row['ci_low'])} to {_percent(row['ci_high'])})"
        for _, row in frame.iterrows()
    )


def main_finding(results: dict, metric_label: str) -> list[str]:
    """One paragraph per comparison, intervals included."""
    lines = []
    for comparison, result in results.items():
        counts = tally(result["summaries"][HEADLINE])
        if not counts["conditions"]:
            continue
        lines.append(
            f"- **{comparison.a} vs {comparison.partner} ({comparison.b})**, {metric_label}: "
            f"A-S is better in {counts['better']}, worse in {counts['worse']} and not "
            f"distinguishable in {counts['same']} of {counts['conditions']} held-out conditions "
            f"(95 % bootstrap interval of the median paired ratio excluding 1 or not). The "
            f"median over conditions of the per-condition median change is "
            f"{_percent(counts['median'])} (from {_percent(counts['low'])} to "
            f"{_percent(counts['high'])}). Largest gains: {_extreme(counts['best']) or 'none'}; "
            f"largest losses: {_extreme(counts['worst']) or 'none'}."
        )
    return lines


def _order(runs: pd.DataFrame) -> list[str]:
    return list(dict.fromkeys(runs[CONDITION].dropna()))


def conditions_table(runs: pd.DataFrame) -> pd.DataFrame:
    """The conditions with their description, and the peak slider force and failures."""
    rows = []
    for condition in _order(runs):
        of = runs[runs[CONDITION] == condition]
        reference = of[of[ARM].astype(str).str.startswith("as_")]
        peak = reference["torque_max_Nm"].max() if "torque_max_Nm" in reference else np.nan
        rows.append(
            {
                "condition": condition,
                "split": of[SPLIT].iloc[0] if SPLIT in of else "",
                "what": of[DESCRIPTION].iloc[0] if DESCRIPTION in of else "",
                "peak torque (N*m), A-S": peak,
                "runs": len(of),
                "failed runs": int((of["status"] != "completed").sum()),
            }
        )
    return pd.DataFrame(rows)


def failed_runs(runs: pd.DataFrame) -> pd.DataFrame:
    failed = runs[runs["status"] != "completed"]
    columns = [c for c in ("job", CONDITION, ARM, "status", "reason") if c in failed]
    return failed[columns].rename(columns={CONDITION: "condition", ARM: "arm"})


def run_index(runs: pd.DataFrame) -> pd.DataFrame:
    """Where every number comes from: the job directory of each (condition, arm)."""
    table = runs[[CONDITION, ARM, "job"]].rename(columns={CONDITION: "condition", ARM: "arm"})
    return table.pivot_table(index="condition", columns="arm", values="job", aggfunc="first")


def leg_error_figure(runs: pd.DataFrame, condition: str, arms: list[str], report_dir: Path):
    """Each leg's tracking error over time in ``condition`` under ``arms`` (replicate 0), from
    the runs' ``timeseries.parquet``; None when the condition kept no time series."""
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


def surviving_table(results: dict, order: list[str], metric: str = HEADLINE) -> pd.DataFrame:
    """Per condition and A-S arm: how much of its benefit over plain adaptive survives gain
    matching, ``(1 - median r_matched) / (1 - median r_adaptive)``, with a 95 % paired bootstrap
    interval (each replicate's two ratios share its A-S run, so they are resampled together).
    Undefined where the interval of ``r_adaptive`` includes 1: no benefit to attribute."""
    rows = []
    by_arm: dict[str, dict] = {}
    for comparison, result in results.items():
        by_arm.setdefault(comparison.a, {})[comparison.partner] = result
    for arm, partners in by_arm.items():
        if "plain adaptive" not in partners or "matched adaptive" not in partners:
            continue
        adaptive, matched = partners["plain adaptive"], partners["matched adaptive"]
        summary = adaptive["summaries"][metric].set_index(CONDITION)
        for condition in order:
            a = adaptive["pairs"][adaptive["pairs"][CONDITION] == condition]
            m = matched["pairs"][matched["pairs"][CONDITION] == condition]
            both = a.merge(m, on=[CONDITION, "replicate"], suffixes=("_ad", "_m"))
            row = {"arm": arm, "condition": condition, "pairs": len(both)}
            if len(both) < 2 or condition not in summary.index:
                rows.append(row | {"surviving": np.nan, "low": np.nan, "high": np.nan})
                continue
            r_ad = np.abs(both[f"{metric}_a_ad"]) / np.abs(both[f"{metric}_b_ad"])
            r_m = np.abs(both[f"{metric}_a_m"]) / np.abs(both[f"{metric}_b_m"])
            point = surviving_fraction(r_ad.to_numpy(), r_m.to_numpy())
            low = high = np.nan
            stats = summary.loc[condition]
            if stats["differs"] and stats["ci_high"] < 1.0:
                low, high = paired_interval(surviving_fraction, (r_ad.to_numpy(), r_m.to_numpy()))
            else:
                point = np.nan
            rows.append(row | {"surviving": point, "low": low, "high": high})
    return pd.DataFrame(rows)


def pooled(results: dict) -> pd.DataFrame:
    """Per comparison: the tally of the headline metric over the conditions."""
    rows = []
    for comparison, result in results.items():
        counts = tally(result["summaries"][HEADLINE])
        rows.append(
            {
                "comparison": comparison.label,
                "partner": comparison.partner,
                "conditions": counts["conditions"],
                "A-S better": counts["better"],
                "A-S worse": counts["worse"],
                "no difference": counts["same"],
                "median ratio": counts["median"],
                "lowest": counts["low"],
                "highest": counts["high"],
            }
        )
    return pd.DataFrame(rows)


def write_robustness_report(
    sweep_dir: Path,
    train_dir: Path | None = None,
    name: str = "robustness",
    out_root: Path = Path("reports"),
    telling_condition: str = "circle_step_leg2",
) -> Path:
    """Write ``<out_root>/<name>/`` (report.md, report.html, ratios.csv, figures) from a
    held-out study sweep and, optionally, the same arms on the training conditions."""
    runs, rows = study_rows(sweep_dir)
    arms = sorted(runs[ARM].dropna().unique())
    found = comparisons(arms)
    if not found:
        raise StudyError(f"{sweep_dir}: no A-S arm with a partner among {arms}")
    report_dir = Path(out_root) / name
    report_dir.mkdir(parents=True, exist_ok=True)
    results = {c: compare(rows, c) for c in found}
    order = _order(runs)
    tables = []
    for comparison, result in results.items():
        for metric, summary in result["summaries"].items():
            tables.append(summary.assign(comparison=comparison.label, metric=metric))
    ratios = pd.concat(tables, ignore_index=True)
    write_atomic(report_dir / "ratios.csv", lambda tmp: ratios.to_csv(tmp, index=False))
    write_parquet(report_dir / "ratios.parquet", ratios.astype({CONDITION: str}))
    simulations = int(rows.shape[0])
    completed = int((rows["status"] == "completed").sum())
    lead = [
        f"Made from `{sweep_dir}` ({len(runs)} runs, {simulations} simulations of which "
        f"{completed} completed; arms {', '.join(arms)}; {len(order)} conditions). Ratios are "
        "A-S over its partner, paired by condition and replicate seed: below 1 A-S is better. "
        "A difference is called only where the 95 % bootstrap interval of the median ratio "
        "excludes 1 (marked *).",
    ]
    sections = [Section(None, lead)]
    label = METRICS[0][1] + " (" + METRICS[0][2] + ")"
    sections.append(Section("Main finding", main_finding(results, label)))
    # PD at its untuned default gains is 5-200x worse than A-S: on the shared ratio axis it
    # would flatten every other panel, so it is in the tables only.
    plotted = [c for c in found if c.b != "pd_default"] or found
    forest = {
        c.label: results[c]["summaries"][HEADLINE].rename(columns={CONDITION: "condition"})
        for c in plotted
    }
    headline_figure = plot_forest(forest, order, report_dir, "forest.png", HEADLINE)
    sync_forest = {
        c.label: results[c]["summaries"]["sync_err_rms_mm_s"].rename(
            columns={CONDITION: "condition"}
        )
        for c in plotted
        if "sync_err_rms_mm_s" in results[c]["summaries"]
    }
    blocks = [headline_figure, pooled(results)]
    if sync_forest:
        blocks.append(
            plot_forest(sync_forest, order, report_dir, "forest-sync.png", "sync_err_rms_mm_s")
        )
    sections.append(Section("Forest plot", blocks))
    for metric, words, unit in METRICS:
        if metric not in rows:
            continue
        sections.append(
            Section(
                f"Per condition: {words} ({unit})",
                [
                    f"Median paired ratio A-S / partner of `{metric}` with its 95 % bootstrap "
                    "interval (* where it excludes 1), and the probability that A-S is better "
                    "in a pair.",
                    condition_table(results, metric, order),
                ],
            )
        )
    survived = surviving_table(results, order)
    if not survived.empty:
        sections.append(
            Section(
                "Is it synchronization or more damping? (gain matching, issue 16)",
                [
                    "The share of A-S's benefit over plain adaptive that survives against "
                    "plain adaptive with A-S's own e_dot and e gains (matched adaptive): 1 "
                    "means all of it is the synchronization (the coupling term and A-S's own "
                    "u in Y theta_hat), 0 all of it the larger velocity gain, below 0 the "
                    "matched controller beats A-S. 95 % paired bootstrap interval; '-' where "
                    "A-S has no benefit over plain adaptive to attribute.",
                    survived,
                ],
            )
        )
    figure = leg_error_figure(
        runs,
        telling_condition,
        [c.b for c in found if c.a == found[0].a] + [found[0].a],
        report_dir,
    )
    if figure is not None:
        sections.append(
            Section(
                f"One condition in time: {telling_condition}",
                [
                    "Each leg's tracking error under A-S and its partners (replicate 0): does "
                    "coupling spread a one-leg error to the healthy legs, or remove the "
                    "synchronization error?",
                    figure,
                ],
            )
        )
    if train_dir is not None:
        train_runs, train_rows = study_rows(train_dir)
        train_arms = sorted(train_runs[ARM].dropna().unique())
        train_results = {c: compare(train_rows, c) for c in comparisons(train_arms)}
        side = pooled(train_results).assign(split="train")
        held = pooled(results).assign(split="held out")
        sections.append(
            Section(
                "Training vs held-out conditions",
                [
                    f"The same comparison on the training conditions (`{train_dir}`) beside "
                    "the held-out ones: does what holds where the gains were tuned hold "
                    "elsewhere?",
                    pd.concat([side, held], ignore_index=True),
                    condition_table(train_results, HEADLINE, _order(train_runs)),
                ],
            )
        )
    sections.append(Section("Conditions", [conditions_table(runs)]))
    failed = failed_runs(runs)
    excluded = sum(len(r["excluded"]) for r in results.values())
    sections.append(
        Section(
            "Failed runs and excluded pairs",
            [
                f"{len(failed)} runs did not complete; {excluded} pairs were excluded because "
                "one side failed (they count in no ratio).",
                *([failed] if len(failed) else []),
            ],
        )
    )
    sections.append(Section("Where every number comes from", [run_index(runs).reset_index()]))
    title = f"Robustness study: {name}"
    markdown = render_markdown(title, sections)
    write_atomic(report_dir / "report.md", lambda tmp: tmp.write_text(markdown))
    page = render_html(title, sections, report_dir)
    write_atomic(report_dir / "report.html", lambda tmp: tmp.write_text(page))
    return report_dir
