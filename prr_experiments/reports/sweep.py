"""Sweep reports (SPEC 10): ``prr-report <sweep_dir> [--name NAME] [--out-root reports]``.

Reads every job directory of a sweep (``.hydra/config.yaml``, ``.hydra/overrides.yaml``,
``metrics.json``) and writes ``reports/<name>/``: ``summary.csv`` and ``summary.parquet`` (one
row per run), ``report.md`` and a self-contained ``report.html`` (figures inlined), and the
figures. Runs that differ only in the controller are paired; the synchronization benefit is the
ratio ``|A-S error| / |plain adaptive error|`` per axis (below 1: A-S is better). Failed and
unfinished runs are listed with their reasons, never dropped.
"""

from __future__ import annotations

import argparse
import base64
import html
import importlib.resources
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pandas as pd  # noqa: E402
import yaml  # noqa: E402

from prr_experiments.io import write_atomic, write_figure, write_parquet  # noqa: E402
from prr_experiments.search_spaces import SEARCH_SPACES, edge_of_range  # noqa: E402

#: Metrics compared between paired runs: (metric, label).
BENEFIT_METRICS = (
    ("x_err_max_mm", "x max"),
    ("y_err_max_mm", "y max"),
    ("phi_err_max_deg", "phi max"),
    ("x_err_rms_mm", "x rms"),
    ("y_err_rms_mm", "y rms"),
    ("phi_err_rms_deg", "phi rms"),
)
CONTROLLER_PREFIX = "controller."
HEADLINE = "position_err_rms_mm"


def _flatten(tree, prefix=""):
    if isinstance(tree, dict):
        out = {}
        for key, value in tree.items():
            out.update(_flatten(value, f"{prefix}{key}."))
        return out
    if isinstance(tree, list):
        return {prefix[:-1]: json.dumps(tree)}
    return {prefix[:-1]: tree}


def collect(sweep_dir: Path) -> pd.DataFrame:
    """One row per job directory: ``job``, ``run_dir``, ``overrides``, ``cfg.*``, metrics."""
    rows = []
    for config_file in sorted(Path(sweep_dir).glob("*/.hydra/config.yaml")):
        run_dir = config_file.parent.parent
        config = yaml.safe_load(config_file.read_text())
        overrides_file = run_dir / ".hydra" / "overrides.yaml"
        overrides = yaml.safe_load(overrides_file.read_text()) if overrides_file.exists() else []
        row = {"job": run_dir.name, "run_dir": str(run_dir), "overrides": " ".join(overrides)}
        row.update({f"cfg.{key}": value for key, value in _flatten(config).items()})
        metrics_file = run_dir / "metrics.json"
        if metrics_file.exists():
            row.update(json.loads(metrics_file.read_text()))
        else:
            row["status"] = "unfinished"
            row["reason"] = "no metrics.json: the job was interrupted or is still running"
        rows.append(row)
    frame = pd.DataFrame(rows)
    if not frame.empty:
        frame["job_number"] = pd.to_numeric(frame["job"], errors="coerce")
        frame = frame.sort_values(["job_number", "job"]).drop(columns="job_number")
        frame = frame.reset_index(drop=True)
    return frame


def swept_variables(frame: pd.DataFrame) -> list[str]:
    """Config keys (``cfg.*``) that take more than one value across the runs.

    A ``name`` key that is one-to-one with another varying key of its group (a payload's name
    and its mass) is dropped in favour of that key.
    """
    columns = [c for c in frame.columns if c.startswith("cfg.") and not c.startswith("cfg.hydra")]
    varying = [c for c in columns if frame[c].astype(str).nunique() > 1]
    keep = []
    for column in varying:
        if column.endswith(".name") and column != f"cfg.{CONTROLLER_PREFIX}name":
            group = column[: -len("name")]
            twins = [
                other
                for other in varying
                if other != column
                and other.startswith(group)
                and frame.groupby(column)[other].nunique().max() == 1
                and frame.groupby(other)[column].nunique().max() == 1
            ]
            if twins:
                continue
        keep.append(column)
    return keep


def _label(column: str) -> str:
    return column.removeprefix("cfg.")


def pair_controllers(frame: pd.DataFrame, variables: list[str]) -> pd.DataFrame:
    """A-S runs beside the plain-adaptive run that differs from them only in the controller.

    Returns one row per A-S run with the condition (the non-controller swept variables), both
    run directories and ``ratio <metric>`` = ``|A-S| / |adaptive|`` for :data:`BENEFIT_METRICS`.
    """
    done = frame[frame["status"] == "completed"]
    condition = [v for v in variables if not v.startswith(f"cfg.{CONTROLLER_PREFIX}")]
    controller_column = f"cfg.{CONTROLLER_PREFIX}name"
    if controller_column not in done or done.empty:
        return pd.DataFrame()
    rows = []
    groups = done.groupby(condition, dropna=False) if condition else [((), done)]
    for key, group in groups:
        key = key if isinstance(key, tuple) else (key,)
        baseline = group[group[controller_column] == "adaptive"]
        if baseline.empty:
            continue
        base = baseline.iloc[0]
        for _, run in group[group[controller_column] == "as"].iterrows():
            row = {_label(v): value for v, value in zip(condition, key, strict=True)}
            for column in variables:
                if column.startswith(f"cfg.{CONTROLLER_PREFIX}") and column != controller_column:
                    row[_label(column)] = run[column]
            for metric, label in BENEFIT_METRICS:
                reference = abs(base[metric])
                row[f"ratio {label}"] = abs(run[metric]) / reference if reference > 0 else math.nan
            row["as run"] = run["run_dir"]
            row["adaptive run"] = base["run_dir"]
            rows.append(row)
    return pd.DataFrame(rows)


@dataclass
class Section:
    heading: str
    text: list[str] = field(default_factory=list)
    tables: list[pd.DataFrame] = field(default_factory=list)
    figures: list[str] = field(default_factory=list)


def _fmt(value):
    if isinstance(value, float | np.floating):
        if math.isnan(value):
            return "-"
        if float(value).is_integer() and abs(value) < 1e9:
            return str(int(value))
        return f"{value:.4g}"
    return str(value)


def _markdown_table(table: pd.DataFrame) -> str:
    header = "| " + " | ".join(str(c) for c in table.columns) + " |"
    rule = "| " + " | ".join("---" for _ in table.columns) + " |"
    body = ["| " + " | ".join(_fmt(v) for v in row) + " |" for row in table.itertuples(index=False)]
    return "\n".join([header, rule, *body])


def _ratio_summary(pairs: pd.DataFrame, by: str | None) -> pd.DataFrame:
    ratio_columns = [c for c in pairs.columns if c.startswith("ratio ")]
    if by is None:
        summary = pairs[ratio_columns].median().to_frame().T
        summary.insert(0, "pairs", len(pairs))
        return summary
    grouped = pairs.groupby(by)[ratio_columns].median().reset_index()
    grouped.insert(1, "pairs", pairs.groupby(by).size().to_numpy())
    return grouped


def _percent(ratio: float) -> str:
    """A ratio as a change in words: 0.93 -> "7.0 % smaller", 1.02 -> "2.0 % larger"."""
    change = (1.0 - ratio) * 100
    return f"{abs(change):.1f} % {'smaller' if change >= 0 else 'larger'}"


def _benefit_sentences(pairs: pd.DataFrame, condition: list[str]) -> list[str]:
    """Plain statements of where A-S helps, where it does not, and by how much."""
    if pairs.empty:
        return ["No A-S run has a plain-adaptive partner: no synchronization benefit to report."]
    lines = []
    medians = {label: pairs[f"ratio {label}"].median() for label in ("x max", "y max", "phi max")}
    lines.append(
        f"- Overall ({len(pairs)} pairs), the maximum error with A-S is "
        + ", ".join(f"{_percent(medians[label])} in {label.split()[0]}" for label in medians)
        + " than with plain adaptive control (medians)."
    )
    for label in medians:
        ratios = pairs[f"ratio {label}"].dropna()
        better = int((ratios < 0.99).sum())
        worse = int((ratios > 1.01).sum())
        lines.append(
            f"- {label.split()[0]}: A-S is better by more than 1 % in {better} of {len(ratios)} "
            f"pairs and worse by more than 1 % in {worse}; the ratio ranges from "
            f"{ratios.min():.3f} to {ratios.max():.3f}."
        )
    for column in condition:
        label = _label(column)
        if label not in pairs:
            continue
        by_value = pairs.groupby(label)[["ratio x max", "ratio y max", "ratio phi max"]].median()
        spread = (by_value.max() - by_value.min()).max()
        if spread < 0.01:
            lines.append(
                f"- {label} makes no difference to the benefit (median ratios within "
                f"{spread:.3f} of each other across its values)."
            )
            continue
        x_ratio = by_value["ratio x max"]
        best, worst = x_ratio.idxmin(), x_ratio.idxmax()
        lines.append(
            f"- {label}: the benefit is largest at {_fmt(best)} (x error "
            f"{_percent(x_ratio[best])}) and smallest at {_fmt(worst)} "
            f"({_percent(x_ratio[worst])})."
        )
    return lines


def _controller_sentences(frame: pd.DataFrame) -> list[str]:
    done = frame[frame["status"] == "completed"]
    column = f"cfg.{CONTROLLER_PREFIX}name"
    if column not in done or done[column].nunique() < 2:
        return []
    medians = done.groupby(column)[HEADLINE].median().sort_values()
    ranking = ", ".join(f"{name} {value:.4g} mm" for name, value in medians.items())
    lines = [f"- Median position-error RMS by controller: {ranking}."]
    if "pd" in medians and "as" in medians and medians["pd"] < medians["as"]:
        lines.append(
            f"- The PD baseline (with nominal feedforward, our gains) has {medians['as'] / medians['pd']:.1f} "
            "times less position error than A-S with the paper's gains: at these gains the "
            "synchronization term is a small correction, and the comparison of each controller "
            "at its best needs tuned gains (`prr-tune`)."
        )
    return lines


def _plot_against(frame, pairs, variable, out_dir) -> str:
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    done = frame[frame["status"] == "completed"].copy()
    label = _label(variable)
    controller_column = f"cfg.{CONTROLLER_PREFIX}name"
    numeric = pd.to_numeric(done[variable], errors="coerce")
    x_values = numeric if numeric.notna().all() else done[variable].astype(str)
    done["_x"] = x_values
    for name, group in done.groupby(controller_column):
        medians = group.groupby("_x")[HEADLINE].median()
        axes[0].plot(medians.index, medians.to_numpy(), "o-", label=name)
    axes[0].set_xlabel(label)
    axes[0].set_ylabel(f"median {HEADLINE}")
    axes[0].grid(alpha=0.3)
    axes[0].legend()
    if not pairs.empty and label in pairs:
        values = pd.to_numeric(pairs[label], errors="coerce")
        xs = values if values.notna().all() else pairs[label].astype(str)
        for metric in ("ratio x max", "ratio y max", "ratio phi max"):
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
    write_figure(out_dir / name, figure)
    plt.close(figure)
    return name


def _is_preset(experiment: str) -> bool:
    """Whether ``experiment`` is one of the shipped ``conf/experiment`` presets."""
    presets = importlib.resources.files("prr_experiments.conf").joinpath("experiment")
    return presets.joinpath(f"{experiment}.yaml").is_file()


def _tuned_section(path: Path) -> Section | None:
    """ "Each controller at its best": the ``prr-tune`` results recorded next to the report."""
    if not path.exists():
        return None
    tuned = json.loads(path.read_text())
    section = Section("Each controller at its best (tuned gains)")
    section.text.append(
        "Gains tuned by `prr-tune` (Optuna TPE, SQLite storage) for the smallest objective under "
        "the motor-torque limit, on the conditions given by the overrides; this, not the sweep "
        "at fixed gains, is the fair comparison of the controllers."
    )
    rows = []
    for controller, entry in sorted(tuned.items(), key=lambda item: item[1]["value"]):
        metrics = entry["metrics"]
        rows.append(
            {
                "controller": controller,
                "conditions": " ".join(entry["overrides"]) or "paper experiment",
                "trials": entry["trials"],
                "torque limit (N*m)": entry["torque_limit_Nm"],
                entry["objective"]: entry["value"],
                "abs x max (mm)": abs(metrics["x_err_max_mm"]),
                "abs y max (mm)": abs(metrics["y_err_max_mm"]),
                "abs phi max (deg)": abs(metrics["phi_err_max_deg"]),
                "max torque (N*m)": metrics["torque_max_Nm"],
                "gains": ", ".join(f"{k}={v:.4g}" for k, v in entry["gains"].items()),
            }
        )
    table = pd.DataFrame(rows)
    section.tables.append(table)
    edges = _gains_at_edges(tuned)
    if edges:
        section.text.append(
            "- At the edge of the search range (within a factor 1.25 of a bound; a wider range "
            "might do better): " + "; ".join(edges) + "."
        )
    synchronization = tuned.get("as", {}).get("gains", {}).get("Gamma")
    if synchronization is not None:
        if edge_of_range("as", "Gamma", synchronization) == "low":
            section.text.append(
                f"- The tuned A-S has Gamma = {synchronization:.3g}, the bottom of its range: under "
                "these conditions the tuner switches the synchronization term off."
            )
    trials = sorted({entry["trials"] for entry in tuned.values()})
    section.text.append(
        f"- With {', '.join(map(str, trials))} trials per controller, differences of a few "
        "percent between the tuned controllers may not survive more trials."
    )
    if len(rows) > 1:
        objective = next(iter(tuned.values()))["objective"]
        best, runner_up = rows[0], rows[1]
        section.text.append(
            f"- At its best, {best['controller']} has the smallest {objective} "
            f"({best[objective]:.4g}), {runner_up[objective] / best[objective]:.2f} times less "
            f"than {runner_up['controller']} ({runner_up[objective]:.4g})."
        )
    return section


def _gains_at_edges(tuned: dict) -> list[str]:
    edges = []
    for controller, entry in tuned.items():
        for gain, value in entry["gains"].items():
            if edge_of_range(controller, gain, value):
                low, high = SEARCH_SPACES[controller][gain]
                edges.append(f"{controller} {gain} = {value:.4g} (range {low:g} to {high:g})")
    return edges


def _conclusion(pairs: pd.DataFrame, condition: list[str], tuned_path: Path) -> list[str]:
    """The report's answer in a few sentences, every number computed here."""
    lines = []
    if not pairs.empty:
        medians = {axis: pairs[f"ratio {axis} max"].median() for axis in ("x", "y", "phi")}
        text = (
            "With fixed gains, adding the synchronization error (A-S against plain adaptive) "
            "changes the maximum pose error by a median of "
            + ", ".join(f"{(ratio - 1) * 100:+.1f} % in {axis}" for axis, ratio in medians.items())
            + f" over {len(pairs)} paired runs."
        )
        effects = []
        for column in condition:
            label = _label(column)
            if label not in pairs:
                continue
            by_value = pairs.groupby(label)["ratio x max"].median()
            if by_value.max() - by_value.min() >= 0.01:
                effects.append(
                    f"{label} (x: {(by_value.min() - 1) * 100:+.1f} % at {_fmt(by_value.idxmin())}, "
                    f"{(by_value.max() - 1) * 100:+.1f} % at {_fmt(by_value.idxmax())})"
                )
            else:
                effects.append(f"not on {label}")
        if effects:
            text += " The benefit depends on " + "; ".join(effects) + "."
        lines.append(text)
    if tuned_path.exists():
        tuned = json.loads(tuned_path.read_text())
        if len(tuned) > 1:
            ordered = sorted(tuned.items(), key=lambda item: item[1]["value"])
            best_value = ordered[0][1]["value"]
            objective = ordered[0][1]["objective"]
            lines.append(
                "With each controller's gains tuned under the same torque limit, the "
                f"{objective} is "
                + ", ".join(f"{name} {entry['value']:.4g}" for name, entry in ordered)
                + f": the worst is {ordered[-1][1]['value'] / best_value:.2f} times the best."
            )
    return lines


def _relative(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def build_sections(frame: pd.DataFrame, sweep_dir: Path, out_dir: Path) -> list[Section]:
    variables = swept_variables(frame)
    controller_column = f"cfg.{CONTROLLER_PREFIX}name"
    condition = [v for v in variables if not v.startswith(f"cfg.{CONTROLLER_PREFIX}")]
    # The A-S runs' own gains (Gamma, K_C, ...) are not part of the pairing, but the benefit
    # is broken down by them as by any swept variable.
    breakdown = condition + [
        v for v in variables if v.startswith(f"cfg.{CONTROLLER_PREFIX}") and v != controller_column
    ]
    pairs = pair_controllers(frame, variables)
    breakdown = [
        column
        for column in breakdown
        if _label(column) in pairs and pairs[_label(column)].astype(str).nunique() > 1
    ]
    counts = frame["status"].value_counts()
    experiment = frame["cfg.experiment_name"].iloc[0] if "cfg.experiment_name" in frame else ""
    made_by = (
        f"Made by `prr-run --multirun experiment={experiment} hydra/launcher=joblib`; "
        if experiment and _is_preset(experiment)
        else ""
    )
    overview = Section(
        "Overview",
        [
            made_by + f"`prr-report <sweep dir> --name {out_dir.name}` rebuilds it from disk.",
            f"Sweep `{_relative(sweep_dir)}`: {len(frame)} runs, "
            + ", ".join(f"{count} {status}" for status, count in counts.items())
            + ".",
            "Swept variables: " + (", ".join(f"`{_label(v)}`" for v in variables) or "none") + ".",
            "Every number traces to its run directory (`summary.csv`, column `run_dir`). Errors are "
            "signed maxima (Table 2 style) and RMS of actual minus desired pose, in mm and deg.",
        ],
    )
    oracle = frame.get("oracle")
    if oracle is not None and oracle.fillna(False).astype(bool).any():
        overview.text.append(
            "Runs with `estimator.prediction = oracle` use the true parameters in the estimator: "
            "**simulation only**, labelled `oracle = True` in the tables."
        )
    sections = [
        Section("Main finding", _conclusion(pairs, breakdown, out_dir / "tuned.json")),
        overview,
    ]
    benefit = Section("Synchronization benefit (A-S vs plain adaptive)")
    benefit.text.append(
        "Each A-S run is paired with the plain-adaptive run that differs from it only in the "
        "controller (plain adaptive is A-S with Gamma = 0). Ratio = |A-S error| / |adaptive "
        "error|: below 1, the synchronization error helps."
    )
    benefit.text += _benefit_sentences(pairs, breakdown)
    benefit.text += _controller_sentences(frame)
    if not pairs.empty:
        benefit.tables.append(_ratio_summary(pairs, None))
        for column in breakdown:
            if _label(column) in pairs:
                benefit.tables.append(_ratio_summary(pairs, _label(column)))
    sections.append(benefit)
    if variables:
        plots = Section("Against each swept variable")
        for variable in breakdown or condition:
            plots.figures.append(_plot_against(frame, pairs, variable, out_dir))
        sections.append(plots)
    completed = frame[frame["status"] == "completed"]
    if not completed.empty:
        by_controller = Section("Each controller")
        columns = (
            [f"cfg.{CONTROLLER_PREFIX}name"] if f"cfg.{CONTROLLER_PREFIX}name" in completed else []
        )
        magnitudes = completed.assign(
            **{
                "abs x max (mm)": completed["x_err_max_mm"].abs(),
                "abs y max (mm)": completed["y_err_max_mm"].abs(),
                "abs phi max (deg)": completed["phi_err_max_deg"].abs(),
            }
        )
        shown = [HEADLINE, "abs x max (mm)", "abs y max (mm)", "abs phi max (deg)", "torque_max_Nm"]
        table = (
            magnitudes.groupby(columns)[shown].median().reset_index()
            if columns
            else magnitudes[shown].median().to_frame().T
        )
        by_controller.text.append("Medians over all completed runs.")
        by_controller.tables.append(table)
        sections.append(by_controller)
    tuned = _tuned_section(out_dir / "tuned.json")
    if tuned is not None:
        sections.append(tuned)
    failed = frame[frame["status"] != "completed"]
    failures = Section("Failed and unfinished runs")
    if failed.empty:
        failures.text.append("None: every run completed.")
    else:
        failures.text.append(f"{len(failed)} runs did not complete:")
        failures.tables.append(failed[["job", "status", "reason", "overrides", "run_dir"]])
    sections.append(failures)
    return sections


def render_markdown(title: str, sections: list[Section]) -> str:
    lines = [f"# {title}", ""]
    for section in sections:
        lines += [f"## {section.heading}", ""]
        for paragraph in section.text:
            lines += [paragraph, ""] if not paragraph.startswith("- ") else [paragraph]
        if section.text and section.text[-1].startswith("- "):
            lines.append("")
        for table in section.tables:
            lines += [_markdown_table(table), ""]
        for figure in section.figures:
            lines += [f"![{figure}]({figure})", ""]
    return "\n".join(lines)


def render_html(title: str, sections: list[Section], out_dir: Path) -> str:
    parts = [
        "<!DOCTYPE html><html><head><meta charset='utf-8'>",
        f"<title>{html.escape(title)}</title>",
        "<style>body{font-family:sans-serif;max-width:70em;margin:2em auto}"
        "table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;"
        "padding:0.2em 0.5em;font-size:0.9em}img{max-width:100%}</style></head><body>",
        f"<h1>{html.escape(title)}</h1>",
    ]
    for section in sections:
        parts.append(f"<h2>{html.escape(section.heading)}</h2>")
        items = [p for p in section.text if p.startswith("- ")]
        for paragraph in section.text:
            if not paragraph.startswith("- "):
                parts.append(f"<p>{html.escape(paragraph)}</p>")
        if items:
            parts.append(
                "<ul>" + "".join(f"<li>{html.escape(p[2:])}</li>" for p in items) + "</ul>"
            )
        for table in section.tables:
            parts.append(table.map(_fmt).to_html(index=False, escape=True))
        for figure in section.figures:
            data = base64.b64encode((out_dir / figure).read_bytes()).decode()
            parts.append(f"<img alt='{html.escape(figure)}' src='data:image/png;base64,{data}'>")
    parts.append("</body></html>")
    return "\n".join(parts)


def write_sweep_report(
    sweep_dir: Path, name: str | None = None, out_root: Path = Path("reports")
) -> Path:
    """Build ``<out_root>/<name>/`` from ``sweep_dir``; returns the report folder."""
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise FileNotFoundError(f"sweep directory {sweep_dir} does not exist")
    frame = collect(sweep_dir)
    if frame.empty:
        raise ValueError(f"{sweep_dir} holds no job directories (no */.hydra/config.yaml)")
    name = name or f"sweep-{sweep_dir.name}"
    out_dir = Path(out_root) / name
    out_dir.mkdir(parents=True, exist_ok=True)
    write_atomic(out_dir / "summary.csv", lambda tmp: frame.to_csv(tmp, index=False))
    write_parquet(
        out_dir / "summary.parquet",
        frame.astype({c: str for c in frame.columns if frame[c].dtype == object}),
    )
    sections = build_sections(frame, sweep_dir, out_dir)
    title = f"Sweep report: {name}"
    markdown = render_markdown(title, sections)
    write_atomic(out_dir / "report.md", lambda tmp: tmp.write_text(markdown))
    page = render_html(title, sections, out_dir)
    write_atomic(out_dir / "report.html", lambda tmp: tmp.write_text(page))
    return out_dir


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("sweep_dir", type=Path, help="a sweep directory (outputs/sweeps/<time>)")
    parser.add_argument("--name", help="report name (default: sweep-<sweep dir name>)")
    parser.add_argument("--out-root", type=Path, default=Path("reports"), help="parent folder")
    args = parser.parse_args(argv)
    try:
        out_dir = write_sweep_report(args.sweep_dir, args.name, args.out_root)
    except (FileNotFoundError, ValueError) as error:
        raise SystemExit(f"prr-report: error: {error}") from error
    print(f"prr-report: wrote {out_dir}/report.md, report.html, summary.csv, summary.parquet")


if __name__ == "__main__":
    main()
