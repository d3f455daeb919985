"""Reading a robustness study (SPEC 14, issue 13): its runs and replicates, their labels, and
which arm is compared with which.

A study sweep labels each run with its condition (``study.condition``, ``study.split``,
``study.description``) and its controller arm (``study.arm``, ``<law>_<gains>``, the gains
``paper``, ``default`` or ``tuned``). Each synchronizing law is compared with its diagonal
partner of the same gains (``as`` with the gain-matched plain adaptive ``matched``,
``cross_coupled`` and ``contouring`` with their ``_diagonal``), each A-S arm with plain adaptive
(``adaptive_<g>``, the A-S law with the synchronization term off) and PD (``pd_<g>``, or
``pd_default``), and every tuned arm with tuned PD. Each replicate of a condition is one robot
(SPEC 16), the same for every arm: pairs are by condition and replicate.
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
    # The synchronization family's (issue 24); a study run before them has a section less.
    ("contour_err_rms_mm", "contour error on the true pose, RMS", "mm"),
    ("leg_sync_err_rms_mm", "leg synchronization error |L e| on the truth, RMS", "mm"),
    ("phi_err_rms_deg", "orientation error, RMS", "deg"),
    ("control_effort_N2m2s", "control effort, integral of the squared torques", "N^2 m^2 s"),
    ("torque_chatter_rms_Nm", "torque chattering, RMS of the sample-to-sample change", "N*m"),
)
HEADLINE = METRICS[0][0]
#: The synchronization error, the study's second forest plot.
SYNC_METRIC = "sync_err_rms_mm_s"
#: The questions a study answers, in the order of the report's columns.
COUPLING = "coupling vs diagonal partner"
ADAPTIVE = "A-S vs plain adaptive"
PD_PARTNER = "A-S vs PD"
BEST_TUNED = "tuned arm vs tuned PD"
#: Arm ``<law>_<gains>`` is compared with ``<partner law>_<gains>``: (law, partner law, what
#: the partner is, the question). A synchronizing law against its diagonal partner (SPEC 15:
#: what it beats the partner by is what coupling the legs does; A-S's is the gain-matched
#: plain adaptive controller), then A-S against plain adaptive and against PD.
PARTNERS = (
    ("as", "matched", "matched adaptive", COUPLING),
    ("cross_coupled", "cross_coupled_diagonal", "diagonal partner", COUPLING),
    ("contouring", "contouring_diagonal", "diagonal partner", COUPLING),
    ("as", "adaptive", "plain adaptive", ADAPTIVE),
    ("as", "pd", "PD", PD_PARTNER),
)
#: PD at the documented gains: the partner of every A-S arm without a PD arm of its own gains.
DEFAULT_PD = "pd_default"
#: The common baseline of "which tuned arm is best overall": every tuned arm against it.
TUNED_PD = "pd_tuned"
TUNED = "_tuned"


class StudyError(ValueError):
    """A sweep that is not a study (no ``study.arm`` labels, or no A-S arm)."""


@dataclass(frozen=True)
class Comparison:
    """Arm ``a`` against arm ``b``, a partner of kind ``partner`` for ``question``."""

    a: str
    b: str
    partner: str
    question: str = COUPLING

    @property
    def label(self) -> str:
        return f"{self.a} / {self.b}"


def _gains(arm: str, law: str) -> str | None:
    """The gains suffix of ``arm`` if it is ``<law>_<gains>`` with one word of gains."""
    gains = arm.removeprefix(f"{law}_")
    return gains if gains != arm and "_" not in gains else None


def comparisons(arms: list[str]) -> list[Comparison]:
    """The comparisons among ``arms``, by question (:data:`PARTNERS`, then every tuned arm
    against :data:`TUNED_PD`); an arm whose partner is absent gives none.

    Within a question the arms come in sorted order; a pair already compared (A-S tuned
    against tuned PD) is not repeated.
    """
    found: list[Comparison] = []
    for law, partner_law, partner, question in PARTNERS:
        for arm in sorted(arms):
            gains = _gains(arm, law)
            if gains is None:
                continue
            candidates = [f"{partner_law}_{gains}"] + ([DEFAULT_PD] if partner_law == "pd" else [])
            match = next((c for c in candidates if c in arms), None)
            if match is not None:
                found.append(Comparison(arm, match, partner, question))
    done = {(c.a, c.b) for c in found}
    if TUNED_PD in arms:
        for arm in sorted(arms):
            if arm.endswith(TUNED) and arm != TUNED_PD and (arm, TUNED_PD) not in done:
                found.append(Comparison(arm, TUNED_PD, "tuned PD", BEST_TUNED))
    return found


def baseline_comparisons(found: list[Comparison]) -> list[Comparison]:
    """The comparisons of "which tuned arm is best overall": each tuned arm against
    :data:`TUNED_PD` (A-S's included, whichever question found it)."""
    return [c for c in found if c.b == TUNED_PD and c.a.endswith(TUNED)]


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
