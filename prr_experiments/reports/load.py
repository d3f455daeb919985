"""Reading a sweep from disk: one row per job directory, and the job directories that cannot
be read (:class:`BrokenRun`), each with what is wrong with it.

A job directory is a subdirectory of the sweep holding ``.hydra/`` or ``metrics.json``. A job
is readable when its ``.hydra/config.yaml`` is a YAML mapping, its ``.hydra/overrides.yaml``
(if present) a YAML list of strings, and its ``metrics.json`` (if present) a JSON object with a
``status`` and, for a completed run, the metrics the report compares. A job without
``metrics.json`` is ``unfinished``; so is one that has not even its config yet (Hydra creates
``.hydra/`` and then writes the config: a sweep killed or still running at that instant),
unless the launcher recorded in ``job_failure.json`` that it ended without one (status
``job_failed``: a SLURM job that was cancelled, timed out, ...). Any other problem makes the
job broken. Broken jobs never stop the report: they are listed in it.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import yaml

from prr_experiments.reports.columns import BENEFIT_METRICS, HEADLINE, MAGNITUDES
from prr_experiments.reports.config_rows import LOADER, FlatConfigReader
from prr_experiments.reports.jobs import (
    CONFIG,
    JOB_FAILURE,
    METRICS,
    OVERRIDES,
    in_job_order,
    job_dirs,
    job_order,
)
from prr_experiments.reports.provenance import SweepProvenance, read_provenance
from prr_experiments.tuning import record as tuning_record
from prr_experiments.tuning.record import TunedResult

#: The metrics a completed run must carry: the report compares, ranks and tabulates them.
REQUIRED_METRICS = tuple(
    dict.fromkeys(
        [
            *(metric for metric, _ in BENEFIT_METRICS),
            *MAGNITUDES.values(),
            HEADLINE,
            "torque_max_Nm",
        ]
    )
)
#: Columns every frame of runs has, even an empty one.
BASE_COLUMNS = ("job", "run_dir", "overrides", "status", "reason")
UNFINISHED_REASON = "no metrics.json: the job was interrupted or is still running"
NOT_STARTED_REASON = (
    "no metrics.json and no config yet: the job was interrupted as Hydra set it up, or is starting"
)
BROKEN = "broken"


class TunedResultsError(Exception):
    """``tuned.json`` (the recorded ``prr-tune`` results) cannot be read."""


class BrokenJob(Exception):
    """A job directory cannot be read; the message says which file and what is wrong."""


@dataclass(frozen=True)
class BrokenRun:
    """A job directory the report cannot read.

    Parameters
    ----------
    run_dir : pathlib.Path
        The job directory.
    problem : str
        Which file and what is wrong with it, in one line.
    """

    run_dir: Path
    problem: str


@dataclass(frozen=True)
class SweepRuns:
    """What :func:`collect` read from a sweep.

    Parameters
    ----------
    runs : pandas.DataFrame
        One row per job with a readable config, in job order: ``job``, ``run_dir``,
        ``overrides`` (one string), ``cfg.<key>`` (the flattened config; lists as JSON), then
        the fields of ``metrics.json`` (``status``, ``reason``, metrics). Always has
        :data:`BASE_COLUMNS`. The analysis of the sweep reads these runs only.
    not_started : tuple of pathlib.Path
        Job directories with neither a config nor ``metrics.json`` yet (unfinished, or
        ``job_failed`` with the launcher's reason when they hold ``job_failure.json``).
    broken : tuple of BrokenRun
        The job directories that cannot be read, in job order.
    """

    runs: pd.DataFrame
    not_started: tuple[Path, ...]
    broken: tuple[BrokenRun, ...]
    provenance: SweepProvenance | None = None

    def summary(self) -> pd.DataFrame:
        """Every job directory, in job order: :attr:`runs`, then a row for each job not started
        (status ``unfinished``) and each broken job (status ``broken``, the problem as
        ``reason``), with the columns of :data:`BASE_COLUMNS`."""
        rows = [
            (path, *(launcher_failure(path) or ("unfinished", NOT_STARTED_REASON)))
            for path in self.not_started
        ]
        rows += [(run.run_dir, BROKEN, run.problem) for run in self.broken]
        if not rows:
            return self.runs
        extra = pd.DataFrame(
            [(path.name, str(path), "", status, reason) for path, status, reason in rows],
            columns=BASE_COLUMNS,
        )
        if self.runs.empty:
            return in_job_order(extra)
        return in_job_order(pd.concat([self.runs, extra], ignore_index=True))


def _one_line(error: Exception) -> str:
    return " ".join(str(error).split())


def _what_it_holds(value) -> str:
    return "is empty" if value is None else f"holds a {type(value).__name__}"


def _read_text(run_dir: Path, name: Path) -> str:
    try:
        return (run_dir / name).read_text(encoding="utf-8")
    except FileNotFoundError as error:
        raise BrokenJob(f"{name} is missing") from error
    except UnicodeDecodeError as error:
        raise BrokenJob(
            f"{name} is not UTF-8 text: {error.reason} at byte {error.start}"
        ) from error
    except OSError as error:
        raise BrokenJob(f"{name} cannot be read: {error.strerror or error}") from error


def _yaml_problem(error: yaml.YAMLError) -> str:
    """What is wrong and where (1-based line and column), without PyYAML's source excerpt."""
    mark = getattr(error, "problem_mark", None)
    problem = getattr(error, "problem", None)
    if problem is None or mark is None:
        return _one_line(error)
    return f"{problem} at line {mark.line + 1} column {mark.column + 1}"


def _not_yaml(name: Path, text: str) -> BrokenJob:
    """What is wrong with ``text``, which libyaml refused, in PyYAML's own words."""
    try:
        yaml.safe_load(text)
    except yaml.YAMLError as error:
        return BrokenJob(f"{name} is not valid YAML: {_yaml_problem(error)}")
    return BrokenJob(f"{name} is not valid YAML")


def _read_yaml(run_dir: Path, name: Path):
    text = _read_text(run_dir, name)
    try:
        return yaml.load(text, Loader=LOADER)
    except yaml.YAMLError:
        raise _not_yaml(name, text) from None


def _read_config(run_dir: Path, reader: FlatConfigReader) -> dict:
    """The job's config as one flat row (:mod:`.config_rows`)."""
    text = _read_text(run_dir, CONFIG)
    try:
        row, document = reader.read(text)
    except yaml.YAMLError:
        raise _not_yaml(CONFIG, text) from None
    if row is None:
        raise BrokenJob(f"{CONFIG} is not a YAML mapping (it {_what_it_holds(document)})")
    return row


def _number(value):
    """A metric as a float-compatible value: JSON numbers, null (NaN) and the ``"inf"`` /
    ``"-inf"`` strings :func:`prr_experiments.io.write_json` writes for infinities."""
    if value is None:
        return math.nan
    if value in ("inf", "-inf"):
        return float(value)
    if isinstance(value, int | float) and not isinstance(value, bool):
        return value
    raise ValueError(value)


def _read_metrics(run_dir: Path) -> dict:
    text = _read_text(run_dir, METRICS)
    try:
        metrics = json.loads(text)
    except json.JSONDecodeError as error:
        raise BrokenJob(
            f"{METRICS} is not valid JSON: {error.msg}: line {error.lineno} column {error.colno}"
        ) from error
    if not isinstance(metrics, dict):
        raise BrokenJob(f"{METRICS} is not a JSON object (it {_what_it_holds(metrics)})")
    if not isinstance(metrics.get("status"), str):
        raise BrokenJob(f"{METRICS} has no status (a string)")
    if metrics["status"] == "completed":
        missing = [key for key in REQUIRED_METRICS if key not in metrics]
        if missing:
            raise BrokenJob(f"{METRICS} of a completed run lacks {', '.join(missing)}")
        for key in REQUIRED_METRICS:
            try:
                metrics[key] = _number(metrics[key])
            except ValueError:
                raise BrokenJob(f"{METRICS}: {key} = {metrics[key]!r} is not a number") from None
    return metrics


def _not_started(run_dir: Path) -> bool:
    """Whether the job has neither ``metrics.json`` nor a config with anything in it."""
    if (run_dir / METRICS).exists():
        return False
    try:
        return not (run_dir / CONFIG).read_text(encoding="utf-8").strip()
    except FileNotFoundError:
        return True
    except (OSError, ValueError):
        return False  # unreadable: broken, which read_job says how


def read_job(run_dir: Path, reader: FlatConfigReader | None = None) -> dict:
    """One row of :attr:`SweepRuns.runs` for ``run_dir``; ``reader``: the sweep's, which reads
    a config from the one it read before (:mod:`.config_rows`).

    Raises
    ------
    BrokenJob
        If a file of the job cannot be read or does not hold what a job writes.
    """
    config = _read_config(run_dir, reader if reader is not None else FlatConfigReader())
    overrides = _read_yaml(run_dir, OVERRIDES) if (run_dir / OVERRIDES).exists() else []
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        raise BrokenJob(f"{OVERRIDES} is not a YAML list of overrides (strings)")
    row = {"job": run_dir.name, "run_dir": str(run_dir), "overrides": " ".join(overrides)}
    row.update({f"cfg.{key}": value for key, value in config.items()})
    if (run_dir / METRICS).exists():
        row.update(_read_metrics(run_dir))
    else:
        row["status"], row["reason"] = launcher_failure(run_dir) or (
            "unfinished",
            UNFINISHED_REASON,
        )
    return row


def launcher_failure(run_dir: Path) -> tuple[str, str] | None:
    """``(status, reason)`` from the job's ``job_failure.json``; None without a readable one
    (the job is then simply unfinished)."""
    try:
        record = json.loads((run_dir / JOB_FAILURE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    if not isinstance(record, dict):
        return None
    status, reason = record.get("status"), record.get("reason")
    return (status, reason) if isinstance(status, str) and isinstance(reason, str) else None


def collect(sweep_dir: Path) -> SweepRuns:
    """Read every job directory of ``sweep_dir``.

    Parameters
    ----------
    sweep_dir : pathlib.Path
        A sweep directory (``hydra.sweep.dir``).

    Returns
    -------
    SweepRuns
        The readable jobs as a frame, the jobs not started, and the broken jobs.

    Raises
    ------
    SweepDirError
        If ``sweep_dir`` does not exist or holds no job directory.
    """
    rows, not_started, broken = [], [], []
    reader = FlatConfigReader()
    for run_dir in job_dirs(sweep_dir):
        if _not_started(run_dir):
            not_started.append(run_dir)
            continue
        try:
            rows.append(read_job(run_dir, reader))
        except BrokenJob as error:
            broken.append(BrokenRun(run_dir, str(error)))
    runs = in_job_order(pd.DataFrame(rows)) if rows else pd.DataFrame(columns=BASE_COLUMNS)
    return SweepRuns(
        runs,
        tuple(sorted(not_started, key=lambda path: job_order(path.name))),
        tuple(sorted(broken, key=lambda run: job_order(run.run_dir.name))),
        read_provenance(sweep_dir),
    )


def read_tuned(path: Path) -> dict[str, TunedResult] | None:
    """The ``prr-tune`` results recorded in ``path`` (``tuned.json``), None if there are none
    (:func:`prr_experiments.tuning.record.read_tuned`).

    Raises
    ------
    TunedResultsError
        If the file exists but is not a ``tuned.json`` record.
    """
    try:
        return tuning_record.read_tuned(path)
    except tuning_record.TunedFileError as error:
        raise TunedResultsError(str(error)) from error
