"""The synchronization-family report (SPEC 15, issue 24 item 7): which synchronization helps?

``prr-run --multirun experiment=sync_family hydra/launcher=joblib`` writes it at the end of the
sweep, and ``prr-report <sweep> --name sync-family`` rebuilds it: ``<out_root>/<name>/`` holds
``report.md`` and the self-contained ``report.html``, ``ratios.csv`` and ``ratios.parquet``
(every statistic of every comparison, metric and condition), ``medians.csv`` (every
controller's medians per condition) and the forest plots. Its numbers are
:mod:`.family_analysis`'s and its sentences :mod:`.family_text`'; this module puts them in
order, draws the figures and writes the files.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from prr_experiments.io import write_atomic
from prr_experiments.reports import family_text as text
from prr_experiments.reports.columns import CONTROLLER_COLUMN
from prr_experiments.reports.family_analysis import (
    MEDIAN_ONLY,
    METRICS,
    OVERALL,
    PARTNERS,
    SHARE,
    Family,
    FamilyError,
    by_condition,
    compare_family,
    failed_runs,
    ratios_table,
)
from prr_experiments.reports.forest import CONDITION as FOREST_CONDITION
from prr_experiments.reports.forest import plot_forest
from prr_experiments.reports.render import (
    Figure,
    Section,
    render_markdown,
    write_pages,
    write_ratio_tables,
)
from prr_experiments.reports.robustness_load import CONDITION, DESCRIPTION

Results = text.Results


def _forest(results: Results, metric: str, order: list[str], report_dir: Path) -> Figure | None:
    """The forest plot of ``metric``: each law against its partner and against A-S (the
    partners, plain adaptive and PD against A-S are in the tables only: PD's ratios would
    flatten the others' on the shared axis); None when no comparison has it."""
    panels = {
        comparison.label: result.summaries[metric].rename(columns={CONDITION: FOREST_CONDITION})
        for comparison, result in results.items()
        if metric in result.summaries and (comparison.kind == "partner" or comparison.a in PARTNERS)
    }
    if not panels:
        return None
    return plot_forest(panels, [*order, OVERALL], report_dir, f"forest-{metric}.png", metric)


def _ratio_sections(family: Family, results: Results, report_dir: Path) -> list[Section]:
    sections = []
    for metric, words, unit in METRICS:
        heading = f"{words[:1].upper()}{words[1:]} ({unit})"
        if not any(metric in result.summaries for result in results.values()):
            sections.append(Section(heading, [f"`{metric}`: not recorded."]))
            continue
        figure = _forest(results, metric, family.conditions, report_dir)
        blocks = [
            text.PARTNER_TABLE.format(metric=metric),
            text.ratio_table(results, metric, "partner", family.conditions),
            text.REFERENCE_TABLE.format(metric=metric),
            text.ratio_table(results, metric, "A-S", family.conditions),
        ]
        sections.append(Section(heading, [*blocks, *([figure] if figure else [])]))
    return sections


def _share_section(family: Family) -> Section:
    table = by_condition(family, SHARE, pooled=True)
    if table.empty:
        return Section("The coupling's share of the feedback force", [f"`{SHARE}`: not recorded."])
    return Section("The coupling's share of the feedback force", [text.SHARE, table])


def _medians_section(family: Family) -> Section:
    blocks = []
    for metric, _, unit in (*METRICS, *MEDIAN_ONLY):
        table = by_condition(family, metric)
        if not table.empty:
            blocks += [text.MEDIANS.format(metric=metric, unit=unit), table]
    return Section("Each controller's errors", blocks or ["No metric of the family recorded."])


def _conditions_table(family: Family) -> pd.DataFrame:
    runs = family.runs
    rows = []
    for condition in family.conditions:
        of = runs[runs[CONDITION] == condition]
        rows.append(
            {
                "condition": condition,
                "what": of[DESCRIPTION].iloc[0] if DESCRIPTION in of else "",
                "runs": len(of),
                "failed runs": int((of["status"] != "completed").sum()),
            }
        )
    return pd.DataFrame(rows)


def _run_index(family: Family) -> pd.DataFrame:
    """Where every number comes from: the job directory of each (condition, controller)."""
    table = family.runs[[CONDITION, CONTROLLER_COLUMN, "job"]].rename(
        columns={CONDITION: "condition", CONTROLLER_COLUMN: "controller"}
    )
    index = table.pivot_table(
        index="condition", columns="controller", values="job", aggfunc="first"
    )
    return index.reindex(index=family.conditions, columns=family.controllers).reset_index()


def build_sections(family: Family, results: Results, report_dir: Path) -> list[Section]:
    """The sections of the family report; writes its figures into ``report_dir``.

    Returns
    -------
    list of Section
        Lead, answer, what the intervals mean, one section per metric (tables against the
        partner and against A-S, forest plot), the coupling's share, each controller's errors,
        conditions, failures, where every number comes from.
    """
    failed = failed_runs(family.runs)
    excluded = sum(len(result.excluded) for result in results.values())
    failures = [text.failures(len(failed), excluded), *([failed] if len(failed) else [])]
    return [
        Section(None, [text.lead(family)]),
        Section("Answer", text.answer(results)),
        Section("What the intervals mean", [text.intervals(family)]),
        *_ratio_sections(family, results, report_dir),
        _share_section(family),
        _medians_section(family),
        Section("Conditions", [_conditions_table(family)]),
        Section("Failed runs and excluded pairs", failures),
        Section("Where every number comes from", [_run_index(family)]),
    ]


def write_family_report(family: Family, report_dir: Path) -> Path:
    """Write the family report of ``family`` into ``report_dir`` (see the module docstring).

    Raises
    ------
    FamilyError
        If no law of the sweep has its partner (nothing is written).
    """
    results = compare_family(family)
    if not any(comparison.kind == "partner" for comparison in results):
        raise FamilyError(f"{family.sweep_dir}: no law with its partner among {family.controllers}")
    report_dir = write_ratio_tables(report_dir, ratios_table(results), CONDITION)
    recorded = [m for m, _, _ in (*METRICS, *MEDIAN_ONLY)] + [SHARE]
    recorded = [m for m in recorded if m in family.rows]
    medians = pd.concat(
        [by_condition(family, m).assign(metric=m) for m in recorded], ignore_index=True
    )
    write_atomic(report_dir / "medians.csv", lambda tmp: medians.to_csv(tmp, index=False))
    sections = build_sections(family, results, report_dir)
    title = f"Synchronization family: {report_dir.name}"
    write_pages(report_dir, render_markdown(title, sections))
    return report_dir
