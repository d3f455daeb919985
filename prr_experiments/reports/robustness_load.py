"""Reading a robustness study (SPEC 14, issue 13): its runs and replicates, their labels, and
which arm is compared with which.

A study sweep labels each run with its condition (``study.condition``, ``study.split``,
``study.description``) and its controller arm (``study.arm``). Each A-S arm ``as_<g>`` is
compared with the arms of the same gains ``<g>``: plain adaptive (``adaptive_<g>``, the A-S law
with the synchronization term off), the gain-matched plain adaptive (``matched_<g>``, A-S's
``e_dot`` and ``e`` gains without the coupling term) and PD (``pd_<g>``, or ``pd_default``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import pandas as pd

from prr_experiments.reports.load import collect
from prr_experiments.reports.replicates import replicate_rows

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
    ("control_effort_N2m2s", "control effort, integral of the squared torques", "N^2 m^2 s"),
    ("torque_chatter_rms_Nm", "torque chattering, RMS of the sample-to-sample change", "N*m"),
)
HEADLINE = METRICS[0][0]
#: The synchronization error, the study's second forest plot.
SYNC_METRIC = "sync_err_rms_mm_s"
#: Partner arm prefixes and what they are, in the order of the report's columns.
PARTNERS = (
    ("adaptive", "plain adaptive"),
    ("matched", "matched adaptive"),
    ("pd", "PD"),
)
#: PD at the documented gains: the partner of every A-S arm without a PD arm of its own gains.
DEFAULT_PD = "pd_default"


class StudyError(ValueError):
    """A sweep that is not a study (no ``study.arm`` labels, or no A-S arm)."""


@dataclass(frozen=True)
class Comparison:
    """A-S arm ``a`` against arm ``b``, a partner of kind ``partner`` (:data:`PARTNERS`)."""

    a: str
    b: str
    partner: str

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
            candidates = [f"{prefix}_{gains}"] + ([DEFAULT_PD] if prefix == "pd" else [])
            match = next((c for c in candidates if c in arms), None)
            if match is not None:
                found.append(Comparison(arm, match, partner))
    return found


def is_study(runs: pd.DataFrame) -> bool:
    """Whether a sweep's runs are a study's (labelled by ``study.arm``)."""
    return ARM in runs and bool(runs[ARM].notna().any())


@dataclass(frozen=True)
class Study:
    """A study sweep as the report reads it.

    Parameters
    ----------
    sweep_dir : pathlib.Path
        The sweep directory.
    runs : pandas.DataFrame
        One row per job (:attr:`.load.SweepRuns.runs`).
    rows : pandas.DataFrame
        One row per replicate (:func:`.replicates.replicate_rows`), with the study labels.
    """

    sweep_dir: Path
    runs: pd.DataFrame
    rows: pd.DataFrame

    @property
    def arms(self) -> list[str]:
        """The arms, sorted."""
        return sorted(self.runs[ARM].dropna().unique())

    @property
    def conditions(self) -> list[str]:
        """The conditions, in job order (the order of the sweep's ``study.condition`` list)."""
        return list(dict.fromkeys(self.runs[CONDITION].dropna()))


def study_of(sweep_dir: Path, runs: pd.DataFrame) -> Study:
    """The :class:`Study` of runs already read from ``sweep_dir``.

    Raises
    ------
    StudyError
        If the runs have no ``study.arm`` labels.
    """
    if not is_study(runs):
        raise StudyError(f"{sweep_dir} is not a study sweep: its runs have no study.arm")
    return Study(Path(sweep_dir), runs, replicate_rows(runs))


def read_study(sweep_dir: Path) -> Study:
    """Read the study sweep ``sweep_dir``.

    Raises
    ------
    SweepDirError
        If ``sweep_dir`` does not exist or holds no job directory.
    StudyError
        If its runs have no ``study.arm`` labels.
    """
    return study_of(sweep_dir, collect(Path(sweep_dir)).runs)
