"""The robustness study's report (SPEC 14, issue 13): where the synchronization error helps.

``prr-report <study sweep> --name robustness [--train <training sweep>]`` writes
``<out_root>/<name>/``: ``report.md`` and the self-contained ``report.html``, ``ratios.csv``
and ``ratios.parquet`` (every per-condition statistic of every comparison and metric), the
forest plots and one condition's legs over time. Reading the study is
:mod:`.robustness_load`'s, its numbers :mod:`.robustness_analysis`'s, its sentences
:mod:`.robustness_findings`' and its figures :mod:`.robustness_figures`'; this module puts them
in order and writes them.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from prr_experiments.io import write_atomic, write_parquet
from prr_experiments.reports import robustness_findings as text
from prr_experiments.reports.render import Section, render_markdown, write_pages
from prr_experiments.reports.robustness_analysis import (
    ComparisonResult,
    compare_all,
    conditions_table,
    failed_runs,
    pooled,
    ratios_table,
    run_index,
    surviving_table,
)
from prr_experiments.reports.robustness_figures import forest_figure, leg_error_figure
from prr_experiments.reports.robustness_load import (
    CONDITION,
    HEADLINE,
    METRICS,
    SYNC_METRIC,
    Comparison,
    Study,
    StudyError,
    read_study,
)

#: The condition whose legs are drawn over time: a one-leg step, where coupling could spread
#: the error to the healthy legs.
TELLING_CONDITION = "circle_step_leg2"

Results = dict[Comparison, ComparisonResult]


def _forest_section(results: Results, order: list[str], report_dir: Path) -> Section:
    blocks = [
        forest_figure(results, HEADLINE, order, report_dir, "forest.png"),
        pooled(results),
        forest_figure(results, SYNC_METRIC, order, report_dir, "forest-sync.png"),
    ]
    return Section("Forest plot", [block for block in blocks if block is not None])


def _per_condition_sections(study: Study, results: Results) -> list[Section]:
    return [
        Section(
            f"Per condition: {words} ({unit})",
            [
                text.PER_CONDITION.format(metric=metric),
                text.condition_table(results, metric, study.conditions),
            ],
        )
        for metric, words, unit in METRICS
        if metric in study.rows
    ]


def _legs_section(study: Study, results: Results, report_dir: Path, condition: str):
    """The legs of the first A-S arm and its partners over time in ``condition``; None when
    the condition kept no time series."""
    first = next(iter(results))
    arms = [c.b for c in results if c.a == first.a] + [first.a]
    figure = leg_error_figure(study.runs, condition, arms, report_dir)
    if figure is None:
        return None
    return Section(f"One condition in time: {condition}", [text.LEGS, figure])


def _training_section(train: Study, results: Results) -> Section:
    train_results = compare_all(train)
    both = pd.concat(
        [pooled(train_results).assign(split="train"), pooled(results).assign(split="held out")],
        ignore_index=True,
    )
    return Section(
        "Training vs held-out conditions",
        [
            text.TRAINING.format(train_dir=train.sweep_dir),
            both,
            text.condition_table(train_results, HEADLINE, train.conditions),
        ],
    )


def build_sections(
    study: Study,
    results: Results,
    report_dir: Path,
    train: Study | None = None,
    telling_condition: str = TELLING_CONDITION,
) -> list[Section]:
    """The sections of a robustness report; writes its figures into ``report_dir``.

    Parameters
    ----------
    study : Study
        The held-out study.
    results : dict of Comparison to ComparisonResult
        :func:`.robustness_analysis.compare_all` of ``study`` (not empty).
    report_dir : pathlib.Path
        The report folder.
    train : Study or None
        The same arms on the training conditions, reported beside the held-out ones.
    telling_condition : str
        The condition whose legs are drawn over time.

    Returns
    -------
    list of Section
        Lead, main finding, forest plots, per-condition tables, gain matching, one condition in
        time, training vs held out, conditions, failures, where every number comes from.
    """
    label = f"{METRICS[0][1]} ({METRICS[0][2]})"
    sections = [
        Section(None, [text.lead(study)]),
        Section("Main finding", text.main_finding(results, label)),
        _forest_section(results, study.conditions, report_dir),
        *_per_condition_sections(study, results),
    ]
    survived = surviving_table(results, study.conditions)
    if not survived.empty:
        heading = "Is it synchronization or more damping? (gain matching, issue 16)"
        sections.append(Section(heading, [text.SURVIVING, survived]))
    legs = _legs_section(study, results, report_dir, telling_condition)
    if legs is not None:
        sections.append(legs)
    if train is not None:
        sections.append(_training_section(train, results))
    failed = failed_runs(study.runs)
    excluded = sum(len(result.excluded) for result in results.values())
    failures = [text.failures(len(failed), excluded), *([failed] if len(failed) else [])]
    return [
        *sections,
        Section("Conditions", [conditions_table(study)]),
        Section("Failed runs and excluded pairs", failures),
        Section("Where every number comes from", [run_index(study.runs).reset_index()]),
    ]


def write_study_report(
    study: Study,
    report_dir: Path,
    train: Study | None = None,
    telling_condition: str = TELLING_CONDITION,
) -> Path:
    """Write the robustness report of ``study`` into ``report_dir`` (see the module docstring).

    Raises
    ------
    StudyError
        If no A-S arm of the study has a partner (nothing is written).
    """
    results = compare_all(study)
    if not results:
        raise StudyError(f"{study.sweep_dir}: no A-S arm with a partner among {study.arms}")
    report_dir = Path(report_dir)
    report_dir.mkdir(parents=True, exist_ok=True)
    ratios = ratios_table(results)
    write_atomic(report_dir / "ratios.csv", lambda tmp: ratios.to_csv(tmp, index=False))
    write_parquet(report_dir / "ratios.parquet", ratios.astype({CONDITION: str}))
    sections = build_sections(study, results, report_dir, train, telling_condition)
    write_pages(report_dir, render_markdown(f"Robustness study: {report_dir.name}", sections))
    return report_dir


def write_robustness_report(
    sweep_dir: Path,
    train_dir: Path | None = None,
    name: str = "robustness",
    out_root: Path = Path("reports"),
    telling_condition: str = TELLING_CONDITION,
) -> Path:
    """Write ``<out_root>/<name>/`` from a held-out study sweep and, optionally, the same arms
    on the training conditions (both read before anything is written).

    Raises
    ------
    SweepDirError
        If a sweep directory does not exist or holds no job directory.
    StudyError
        If a sweep is not a study, or no A-S arm has a partner.
    """
    study = read_study(sweep_dir)
    train = read_study(train_dir) if train_dir is not None else None
    return write_study_report(study, Path(out_root) / name, train, telling_condition)
