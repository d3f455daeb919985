"""The robustness study's report (SPEC 14, issue 13): where the synchronization error helps.

``prr-report <study sweep> --name robustness [--train <training sweep>]`` writes
``<out_root>/<name>/``: ``report.md`` and the self-contained ``report.html``, ``ratios.csv``
and ``ratios.parquet`` (every per-condition statistic of every comparison and metric),
``overall.csv`` (every comparison's answer over all conditions and robots),
``replicates.parquet`` (every replicate: its job, robot and metrics), the heatmap, the
forest plots and one condition's legs over time. The answer comes first (a paragraph, then the
heatmap), the tables after. Reading the study is :mod:`.robustness_load`'s, its numbers
:mod:`.robustness_analysis`'s, its opening paragraph :mod:`.robustness_answer`'s, its other
sentences :mod:`.robustness_findings`' and its figures :mod:`.robustness_figures`'; this module
puts them in order and writes them.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from prr_experiments.io import write_atomic
from prr_experiments.reports import robustness_findings as text
from prr_experiments.reports.render import Section, render_markdown, write_pages, write_ratio_tables
from prr_experiments.reports.robustness_analysis import (
    OVERALL_METRICS,
    ComparisonResult,
    compare_all,
    conditions_table,
    failed_runs,
    overall_table,
    pooled,
    ranking,
    ratios_table,
    run_index,
    surviving_table,
)
from prr_experiments.reports.robustness_answer import answer, overall_cells
from prr_experiments.reports.robustness_figures import (
    forest_figure,
    heatmap_figure,
    leg_error_figure,
    overall_forest,
)
from prr_experiments.reports.robustness_load import (
    ARM,
    CONDITION,
    HEADLINE,
    METRICS,
    SPLIT,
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


def _answer_sections(results: Results, order: list[str], report_dir: Path) -> list[Section]:
    """The answer, the heatmap, and the overall tables the answer's numbers come from."""
    overall = [
        overall_cells(overall_table(results, metric))
        for metric in OVERALL_METRICS
        if any(metric in result.overall for result in results.values())
    ]
    best = overall_cells(ranking(results))
    return [
        Section("Answer", [answer(results), heatmap_figure(results, order, report_dir)]),
        Section(
            "Overall: every comparison over all conditions and robots",
            [text.OVERALL, *overall, *([text.RANKING, best] if len(best) else [])],
        ),
    ]


def _forest_section(results: Results, order: list[str], report_dir: Path) -> Section:
    blocks = [
        overall_forest(results, report_dir),
        forest_figure(results, HEADLINE, order, report_dir, "forest.png"),
        pooled(results),
        forest_figure(results, SYNC_METRIC, order, report_dir, "forest-sync.png"),
    ]
    return Section("Forest plots", [text.FOREST, *(block for block in blocks if block is not None)])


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
    first = next((c for c in results if c.a.startswith("as_")), next(iter(results)))
    arms = [c.b for c in results if c.a == first.a] + [first.a]
    figure = leg_error_figure(study.runs, condition, arms, report_dir)
    if figure is None:
        return None
    return Section(f"One condition in time: {condition}", [text.LEGS, figure])


def _training_section(train: Study, results: Results) -> Section:
    train_results = compare_all(train)
    both = pd.concat(
        [
            overall_cells(overall_table(train_results)).assign(split="train"),
            overall_cells(overall_table(results)).assign(split="held out"),
        ],
        ignore_index=True,
    ).sort_values("comparison", kind="stable")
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
        Lead, the answer and the heatmap, the overall tables, main finding per comparison,
        forest plots, per-condition tables, gain matching, one condition in time, training vs
        held out, conditions, failures, where every number comes from.
    """
    label = f"{METRICS[0][1]} ({METRICS[0][2]})"
    sections = [
        Section(None, [text.lead(study)]),
        *_answer_sections(results, study.conditions, report_dir),
        Section("Per comparison", text.main_finding(results, label)),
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


#: Every replicate of the study, one row each (:func:`replicate_table`), beside the report.
REPLICATE_TABLE = "replicates.parquet"
#: The per-replicate columns kept in it besides the metrics and the robot's draw.
REPLICATE_KEYS = ("job", CONDITION, ARM, SPLIT, "replicate", "status", "reason")


def replicate_table(study: Study) -> pd.DataFrame:
    """One row per (condition, arm, replicate): its job, labels, seeds, the robot's draw
    (``robot_*``) and the study's metrics, so that any robot reruns alone
    (``sim.first_replicate=<replicate> sim.replicates=1`` with the job's overrides)."""
    rows = study.rows
    keep = [c for c in REPLICATE_KEYS if c in rows]
    keep += [c for c in rows if c.endswith("_seed") or c.startswith("robot_")]
    keep += [name for name, _, _ in METRICS if name in rows]
    return rows[keep].reset_index(drop=True)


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
    report_dir = write_ratio_tables(report_dir, ratios_table(results), CONDITION)
    overall = pd.concat([overall_table(results, m) for m in OVERALL_METRICS], ignore_index=True)
    write_atomic(report_dir / "overall.csv", lambda tmp: overall.to_csv(tmp, index=False))
    rows = replicate_table(study)
    write_atomic(report_dir / REPLICATE_TABLE, lambda tmp: rows.to_parquet(tmp, index=False))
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
