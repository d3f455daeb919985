"""Sweep reports (SPEC 10): what ``prr-report`` and the end-of-sweep callback write.

Reads every job directory of a sweep (``.hydra/config.yaml``, ``.hydra/overrides.yaml``,
``metrics.json``) and writes ``reports/<name>/``: ``summary.csv`` and ``summary.parquet`` (one
row per job directory), ``report.md`` and a self-contained ``report.html`` (figures inlined),
and the figures. Runs that differ only in the controller are paired; the synchronization
benefit is the ratio ``|A-S error| / |plain adaptive error|`` per axis (below 1: A-S is
better), and, with ``controller=adaptive_matched`` runs in the sweep, the same against plain
adaptive at A-S's ``e_dot`` and ``e`` gains (the gain-matched ablation). Failed and unfinished
runs are listed with their reasons, never dropped; so are job directories whose files cannot be
read (broken runs), and the rest of the sweep is reported. A study sweep (runs labelled by
``study.arm``) gets the paired robustness report instead (:mod:`.robustness`).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from prr_experiments.io import folder_lock, write_atomic, write_parquet
from prr_experiments.reports.analysis import (
    controller_medians,
    matched_summary,
    median_ratios,
    oracle_run_count,
)
from prr_experiments.reports.columns import (
    CONTROLLER_COLUMN,
    CONTROLLER_PREFIX,
    FAMILY_METRICS,
    completed,
    condition_variables,
    config_key,
    swept_variables,
)
from prr_experiments.reports.family_analysis import family_of, is_family
from prr_experiments.reports.findings import (
    benefit_sentences,
    controller_sentences,
    main_finding,
    matched_finding,
    tuned_section,
)
from prr_experiments.reports.load import BROKEN, BrokenRun, SweepRuns, collect, read_tuned
from prr_experiments.reports.pairing import pair_controllers
from prr_experiments.reports.render import Section, render_markdown, write_pages
from prr_experiments.reports.robustness_load import is_study, read_study, study_of

#: The metrics of :func:`prr_experiments.control.decomposition.decomposition_metrics` (the
#: report reads them from disk; it does not import the compiled core).
DECOMPOSITION_METRICS = (
    "feedback_velocity_rms_N",
    "feedback_position_rms_N",
    "feedback_coupling_rms_N",
    "model_term_difference_rms_N",
)
TUNED_FILE = "tuned.json"


@dataclass(frozen=True)
class WrittenReport:
    """A report :func:`write_sweep_report` wrote.

    Parameters
    ----------
    report_dir : pathlib.Path
        The report folder.
    broken : tuple of BrokenRun
        The job directories that could not be read (listed in the report).
    """

    report_dir: Path
    broken: tuple[BrokenRun, ...]


def _relative(path: Path) -> str:
    try:
        return str(Path(path).resolve().relative_to(Path.cwd()))
    except ValueError:
        return str(path)


def _overview(sweep: SweepRuns, sweep_dir: Path, report_name: str, variables: list[str]) -> Section:
    frame = sweep.runs
    made_by = (
        f"Made by `{sweep.provenance.command}` (launcher `{sweep.provenance.launcher}`); "
        if sweep.provenance is not None
        else "The sweep's command line is not recorded (no readable `multirun.yaml`); "
    )
    summary = sweep.summary()
    overview = Section(
        "Overview",
        [
            made_by + f"`prr-report <sweep dir> --name {report_name}` rebuilds it from disk.",
            f"Sweep `{_relative(sweep_dir)}`: {len(summary)} runs, "
            + ", ".join(f"{n} {status}" for status, n in summary["status"].value_counts().items())
            + ".",
        ],
    )
    if sweep.broken:
        overview.blocks.append(
            f"**{job_directories(len(sweep.broken))} cannot be read** (see Broken runs): "
            "nothing from them is in the tables and figures."
        )
    overview.blocks += [
        "Swept variables: " + (", ".join(f"`{config_key(v)}`" for v in variables) or "none") + ".",
        "Every number traces to its run directory (`summary.csv`, column `run_dir`). Errors are "
        "signed maxima (Table 2 style) and RMS of actual minus desired pose, in mm and deg.",
    ]
    if oracle_run_count(frame):
        overview.blocks.append(
            "Runs with the oracle estimator (`estimator` = oracle in `summary.csv`) use the true "
            "parameters: **simulation only**."
        )
    return overview


def build_sections(
    sweep: SweepRuns, sweep_dir: Path, report_dir: Path, tuned: dict | None = None
) -> list[Section]:
    """The sections of a sweep report; writes its figures into ``report_dir``.

    Parameters
    ----------
    sweep : SweepRuns
        What :func:`.load.collect` read from the sweep.
    sweep_dir : pathlib.Path
        The sweep directory (named in the overview).
    report_dir : pathlib.Path
        The report folder; its name is the report's name.
    tuned : dict or None
        The ``prr-tune`` results to show (``tuned.json``).

    Returns
    -------
    list of Section
        Main finding, overview, benefit, figures, each controller, tuned gains (with
        ``tuned``), failed and unfinished runs, broken runs (when there are any).
    """
    frame = sweep.runs
    variables = swept_variables(frame)
    # The A-S runs' own gains (Gamma, K_C, ...) are not part of the pairing, but the benefit
    # is broken down by them as by any swept variable.
    breakdown = condition_variables(variables) + [
        v for v in variables if v.startswith(CONTROLLER_PREFIX) and v != CONTROLLER_COLUMN
    ]
    pairs = pair_controllers(frame, variables)
    breakdown = [
        column
        for column in breakdown
        if config_key(column) in pairs and pairs[config_key(column)].astype(str).nunique() > 1
    ]
    matched = matched_summary(pairs)
    sections = [
        Section("Main finding", main_finding(pairs, breakdown, tuned) + matched_finding(matched)),
        _overview(sweep, sweep_dir, report_dir.name, variables),
    ]
    benefit = Section("Synchronization benefit (A-S vs plain adaptive)")
    benefit.blocks.append(
        "Each A-S run is paired with the plain-adaptive run that differs from it only in the "
        "controller (plain adaptive is A-S with Gamma = 0). Ratio = |A-S error| / |adaptive "
        "error|: below 1, the synchronization error helps."
    )
    benefit.blocks += benefit_sentences(pairs, breakdown)
    benefit.blocks += controller_sentences(frame)
    if not pairs.empty:
        benefit.blocks.append(median_ratios(pairs, None))
        benefit.blocks += [median_ratios(pairs, config_key(column)) for column in breakdown]
    sections.append(benefit)
    if not matched.empty:
        sections.append(_ablation_section(frame, pairs, matched, breakdown))
    if variables:
        from prr_experiments.reports.figures import plot_against  # matplotlib: see below

        plots = Section("Against each swept variable")
        for variable in breakdown or condition_variables(variables):
            plots.blocks.append(plot_against(frame, pairs, variable, report_dir))
        sections.append(plots)
    if not completed(frame).empty:
        sections.append(
            Section(
                "Each controller",
                ["Medians over all completed runs.", controller_medians(frame)]
                + _not_recorded(completed(frame)),
            )
        )
    if tuned is not None:
        sections.append(tuned_section(tuned))
    sections.append(_failures_section(sweep))
    if sweep.broken:
        sections.append(_broken_section(sweep.broken))
    return sections


def _not_recorded(done: pd.DataFrame) -> list[str]:
    """A sentence naming the family's metrics (issue 24) that the runs did not record."""
    missing = [f"`{metric}`" for metric in FAMILY_METRICS if metric not in done]
    if not missing:
        return []
    return [f"Not recorded in these runs (made before issue 24): {', '.join(missing)}."]


def _failures_section(sweep: SweepRuns) -> Section:
    """The runs that did not complete (broken ones have their own section)."""
    summary = sweep.summary()
    failed = summary[~summary["status"].isin(["completed", BROKEN])]
    if failed.empty:
        done = (
            "None: every readable run completed." if sweep.broken else "None: every run completed."
        )
        return Section("Failed and unfinished runs", [done])
    return Section(
        "Failed and unfinished runs",
        [
            f"{len(failed)} runs did not complete:",
            failed[["job", "status", "reason", "overrides", "run_dir"]],
        ],
    )


def _ablation_section(
    frame: pd.DataFrame, pairs: pd.DataFrame, matched: pd.DataFrame, breakdown: list[str]
) -> Section:
    """A-S vs plain adaptive and vs gain-matched plain adaptive side by side (issue 16)."""
    section = Section("Gain-matched ablation (A-S vs adaptive vs matched adaptive)")
    section.blocks.append(
        "Expanded, the printed A-S law is plain adaptive control with a larger velocity gain "
        "`K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C`, plus a coupling term "
        "`-(K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot` and another `u` "
        "inside `Y theta_hat`. `controller=adaptive_matched` is plain adaptive control with "
        "A-S's `e_dot` and `e` gains (`K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C`, "
        "`Lambda' = K_r Lambda / K_r'`): what A-S gains against it is what the synchronization "
        "itself contributes. Medians of the paired ratios with 95 % paired bootstrap intervals; "
        "`surviving` = (1 - median vs matched) / (1 - median vs adaptive)."
    )
    section.blocks.append(matched)
    section.blocks += [matched_summary(pairs, config_key(column)) for column in breakdown]
    parts = [key for key in DECOMPOSITION_METRICS if key in frame]
    done = completed(frame)
    if parts and CONTROLLER_COLUMN in done:
        section.blocks.append(
            "The feedback of each controller decomposed (RMS over the run of the norm over "
            "the legs, N; medians over the completed runs): velocity and position parts, the "
            "coupling term, and A-S's `Y theta_hat` minus the matched controller's at the same "
            "`theta_hat`."
        )
        section.blocks.append(done.groupby(CONTROLLER_COLUMN)[parts].median().reset_index())
    return section


def job_directories(count: int) -> str:
    """``"1 job directory"``, ``"3 job directories"``."""
    return f"{count} job director{'y' if count == 1 else 'ies'}"


def _broken_section(broken: tuple[BrokenRun, ...]) -> Section:
    table = pd.DataFrame(
        [
            {"job": run.run_dir.name, "problem": run.problem, "run_dir": str(run.run_dir)}
            for run in broken
        ]
    )
    return Section(
        "Broken runs",
        [
            f"{job_directories(len(broken))} cannot be read; whatever they hold is left out of "
            "this report:",
            table,
        ],
    )


def write_sweep_report(
    sweep_dir: Path,
    name: str | None = None,
    out_root: Path = Path("reports"),
    train_dir: Path | None = None,
) -> WrittenReport:
    """Build ``<out_root>/<name>/`` from ``sweep_dir``, holding the folder's lock
    (:func:`prr_experiments.io.folder_lock`: two sweeps writing one report take turns).

    Parameters
    ----------
    sweep_dir : pathlib.Path
        The sweep directory.
    name : str or None
        The report's name; ``sweep-<sweep dir name>`` when None.
    out_root : pathlib.Path
        The parent of the report folder.
    train_dir : pathlib.Path or None
        A study only: the same arms on the training conditions, reported beside the held-out
        ones (:mod:`prr_experiments.reports.robustness`).

    Returns
    -------
    WrittenReport
        The report folder and the broken runs it lists.

    Raises
    ------
    SweepDirError
        If ``sweep_dir`` does not exist or holds no job directory (nothing is written).
    TunedResultsError
        If the report folder holds a ``tuned.json`` that cannot be read (nothing is written).
    StudyError
        A study only: if a sweep is not a study, or no A-S arm has a partner (nothing is
        written); a family sweep: :class:`.family_analysis.FamilyError`, one of them.
    """
    sweep_dir = Path(sweep_dir)
    sweep = collect(sweep_dir)
    name = name or f"sweep-{sweep_dir.name}"
    report_dir = Path(out_root) / name
    # Everything that can refuse the report is read first: a refused report writes nothing.
    # The study's, the family's and the figures' modules (matplotlib, scipy.stats: 1-2 s) are
    # imported only by the reports that use them.
    if is_study(sweep.runs):
        from prr_experiments.reports.robustness import write_study_report

        # A study's runs carry condition and arm labels: the paired robustness report.
        train = read_study(train_dir) if train_dir is not None else None
        study = study_of(sweep_dir, sweep.runs)
        with folder_lock(report_dir):
            folder = write_study_report(study, report_dir, train)
        return WrittenReport(folder, sweep.broken)
    if is_family(sweep.runs):
        from prr_experiments.reports.family import write_family_report

        family = family_of(sweep_dir, sweep.runs)
        with folder_lock(report_dir):
            folder = write_family_report(family, report_dir)
        return WrittenReport(folder, sweep.broken)
    tuned = read_tuned(report_dir / TUNED_FILE)
    with folder_lock(report_dir):
        report_dir.mkdir(parents=True, exist_ok=True)
        summary = sweep.summary()
        write_atomic(report_dir / "summary.csv", lambda tmp: summary.to_csv(tmp, index=False))
        write_parquet(
            report_dir / "summary.parquet",
            summary.astype({c: str for c in summary.columns if summary[c].dtype == object}),
        )
        sections = build_sections(sweep, sweep_dir, report_dir, tuned)
        write_pages(report_dir, render_markdown(f"Sweep report: {name}", sections))
    return WrittenReport(report_dir, sweep.broken)


def broken_run_lines(broken: tuple[BrokenRun, ...], program: str) -> list[str]:
    """One ``<program>: broken run <dir>: <problem>`` line per broken run."""
    return [f"{program}: broken run {run.run_dir}: {run.problem}" for run in broken]
