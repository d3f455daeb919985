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
import shlex
from dataclasses import dataclass
from pathlib import Path

import pandas as pd
import yaml

from prr_experiments.io import JOB_FAILURE_FILE, METRICS_FILE
from prr_experiments.reports.analysis import BENEFIT_METRICS, HEADLINE, MAGNITUDES
from prr_experiments.tuning import record as tuning_record
from prr_experiments.tuning.record import TunedResult

CONFIG = Path(".hydra") / "config.yaml"
OVERRIDES = Path(".hydra") / "overrides.yaml"
HYDRA = Path(".hydra") / "hydra.yaml"
METRICS = Path(METRICS_FILE)
#: The launcher's record of a job that ended without metrics.json (a failed SLURM job).
JOB_FAILURE = Path(JOB_FAILURE_FILE)
MULTIRUN = Path("multirun.yaml")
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


class SweepDirError(Exception):
    """The sweep directory does not exist, cannot be listed or holds no job directory."""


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
            return _in_job_order(extra)
        return _in_job_order(pd.concat([self.runs, extra], ignore_index=True))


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


def _read_yaml(run_dir: Path, name: Path):
    try:
        return yaml.safe_load(_read_text(run_dir, name))
    except yaml.YAMLError as error:
        raise BrokenJob(f"{name} is not valid YAML: {_yaml_problem(error)}") from error


def _flatten(tree, prefix=""):
    if isinstance(tree, dict):
        out = {}
        for key, value in tree.items():
            out.update(_flatten(value, f"{prefix}{key}."))
        return out
    if isinstance(tree, list):
        return {prefix[:-1]: json.dumps(tree)}
    return {prefix[:-1]: tree}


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


def read_job(run_dir: Path) -> dict:
    """One row of :attr:`SweepRuns.runs` for ``run_dir``.

    Raises
    ------
    BrokenJob
        If a file of the job cannot be read or does not hold what a job writes.
    """
    config = _read_yaml(run_dir, CONFIG)
    if not isinstance(config, dict):
        raise BrokenJob(f"{CONFIG} is not a YAML mapping (it {_what_it_holds(config)})")
    overrides = _read_yaml(run_dir, OVERRIDES) if (run_dir / OVERRIDES).exists() else []
    if not isinstance(overrides, list) or not all(isinstance(o, str) for o in overrides):
        raise BrokenJob(f"{OVERRIDES} is not a YAML list of overrides (strings)")
    row = {"job": run_dir.name, "run_dir": str(run_dir), "overrides": " ".join(overrides)}
    row.update({f"cfg.{key}": value for key, value in _flatten(config).items()})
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


def job_dirs(sweep_dir: Path) -> list[Path]:
    """The job directories of a sweep, in name order.

    Raises
    ------
    SweepDirError
        If ``sweep_dir`` is not a directory, cannot be listed, or holds no job directory.
    """
    sweep_dir = Path(sweep_dir)
    if not sweep_dir.is_dir():
        raise SweepDirError(f"sweep directory {sweep_dir} does not exist")
    try:
        children = sorted(sweep_dir.iterdir())
    except OSError as error:
        raise SweepDirError(f"sweep directory {sweep_dir} cannot be listed: {error}") from error
    jobs = [
        child
        for child in children
        if child.is_dir()
        and any((child / name).exists() for name in (Path(".hydra"), METRICS, JOB_FAILURE))
    ]
    if not jobs:
        raise SweepDirError(
            f"sweep directory {sweep_dir} holds no job directory "
            f"(a subdirectory with {CONFIG} or {METRICS})"
        )
    return jobs


def _in_job_order(frame: pd.DataFrame) -> pd.DataFrame:
    # Hydra numbers its jobs: 0, 1, ..., 10 rather than the name order 0, 1, 10, 2.
    frame = frame.assign(_job_number=pd.to_numeric(frame["job"], errors="coerce"))
    frame = frame.sort_values(["_job_number", "job"]).drop(columns="_job_number")
    return frame.reset_index(drop=True)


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
    for run_dir in job_dirs(sweep_dir):
        if _not_started(run_dir):
            not_started.append(run_dir)
            continue
        try:
            rows.append(read_job(run_dir))
        except BrokenJob as error:
            broken.append(BrokenRun(run_dir, str(error)))
    runs = _in_job_order(pd.DataFrame(rows)) if rows else pd.DataFrame(columns=BASE_COLUMNS)
    return SweepRuns(
        runs,
        tuple(sorted(not_started, key=lambda path: _job_order(path.name))),
        tuple(sorted(broken, key=lambda run: _job_order(run.run_dir.name))),
        read_provenance(sweep_dir),
    )


@dataclass(frozen=True)
class SweepProvenance:
    """How a sweep was made, from its own ``.hydra`` files.

    Parameters
    ----------
    command : str
        The command line that ran it (``prr-run --multirun <overrides>``, shell-quoted).
    launcher : str
        The launcher chosen (``hydra/launcher``: ``basic``, ``joblib``, ``slurm``, ...).
    """

    command: str
    launcher: str


def read_provenance(sweep_dir: Path) -> SweepProvenance | None:
    """The command line and launcher of a sweep, None if its files do not say.

    Read from ``<sweep_dir>/multirun.yaml`` (the sweep's config as Hydra saved it, with the
    command line's overrides as typed), else from the first job's ``.hydra/hydra.yaml`` (then
    the overrides are that job's, swept values resolved).
    """
    sweep_dir = Path(sweep_dir)
    candidates = [sweep_dir / MULTIRUN]
    try:
        candidates += [path / HYDRA for path in job_dirs(sweep_dir)[:1]]
    except SweepDirError:
        pass
    for path in candidates:
        try:
            config = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, ValueError, yaml.YAMLError):
            continue
        hydra = config.get("hydra", config) if isinstance(config, dict) else None
        try:
            # hydra.mode=MULTIRUN is how Hydra records --multirun itself.
            overrides = [
                *(o for o in hydra["overrides"]["hydra"] if o != "hydra.mode=MULTIRUN"),
                *hydra["overrides"]["task"],
            ]
            launcher = hydra["runtime"]["choices"]["hydra/launcher"]
        except (KeyError, TypeError):
            continue
        if not all(isinstance(o, str) for o in overrides) or not isinstance(launcher, str):
            continue
        command = shlex.join(["prr-run", "--multirun", *overrides])
        return SweepProvenance(command, launcher)
    return None


def _job_order(name: str) -> tuple[float, str]:
    # The order of _in_job_order: numbered jobs by number, then the others by name.
    try:
        return float(name), name
    except ValueError:
        return math.inf, name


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
