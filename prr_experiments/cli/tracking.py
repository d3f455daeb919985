"""MLflow tracking of ``prr-run``'s runs (``tracking=mlflow``; README, "Track runs in MLflow").

Each job that ends with a ``metrics.json`` becomes an MLflow run: its flattened config as
params (lists as JSON, as in a sweep's ``summary.csv``), every number of its ``metrics.json``
as a metric (a replicated run's medians and intervals too), its status, reason and other
labels as tags, and its figures, ``metrics.json`` and Hydra config as artifacts. A sweep is
one parent run: :func:`start_sweep` creates it and writes its id, experiment and store to the
sweep directory's :data:`PARENT_FILE`, which every job reads, since joblib workers are other
processes and SLURM tasks other machines; the children carry MLflow's parent tag.

Tracking never costs a run its files: a failure of the tracker (a server down, a bad URI) is
one warning line on stderr, and the run or sweep goes on. MLflow is imported here only, inside
the functions, so ``tracking=none`` imports nothing of it.
"""

from __future__ import annotations

import json
import logging
import math
import os
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from prr_experiments.allowed import is_number
from prr_experiments.config.groups.tracking import MlflowSettings
from prr_experiments.io import METRICS_FILE, write_json

#: In a sweep directory: the parent run (``run_id``, ``experiment_id``, ``tracking_uri``), or
#: ``failed`` (why the parent could not be made: its jobs then log nothing, and say nothing).
PARENT_FILE = "mlflow_parent.json"
#: MLflow's tag of a child run's parent (what its UI nests runs by).
PARENT_TAG = "mlflow.parentRunId"
#: MLflow's HTTP client retries a refused request 7 times over minutes by default; a run waits
#: for its tracker at most about this long instead. A value in the environment wins.
HTTP_DEFAULTS = {"MLFLOW_HTTP_REQUEST_MAX_RETRIES": "2", "MLFLOW_HTTP_REQUEST_TIMEOUT": "10"}
#: Artifacts of a run besides ``metrics.json``: its figures and animation.
ARTIFACT_PATTERNS = ("*.png", "mechanism.gif", "mechanism.mp4")
#: The Hydra files logged under ``hydra/``: the whole config and the overrides that made it.
HYDRA_FILES = ("config.yaml", "overrides.yaml")
#: Characters of an error kept in the warning line.
WARNING_LENGTH = 300


def tracking_uri(settings: MlflowSettings) -> str:
    """``tracking.uri``, else ``MLFLOW_TRACKING_URI``, else the file store ``./mlruns``."""
    return (
        settings.uri or os.environ.get("MLFLOW_TRACKING_URI") or Path("mlruns").resolve().as_uri()
    )


def _client(uri: str):
    """An MLflow client of store ``uri``.

    MLflow 3 refuses its file store unless ``MLFLOW_ALLOW_FILE_STORE`` is set (it would have
    users move to SQLite); a sweep's parallel jobs write one store at once, which the file
    store takes (a folder per run) and SQLite does not, so it is allowed here.
    """
    for name, value in HTTP_DEFAULTS.items():
        os.environ.setdefault(name, value)
    # urllib3 logs every retry of a refused request as a warning of its own (into the run's
    # log); a tracker's failure is the one line of :func:`warn`.
    logging.getLogger("urllib3.connectionpool").setLevel(logging.ERROR)
    if uri.startswith("file:") or "://" not in uri:
        os.environ.setdefault("MLFLOW_ALLOW_FILE_STORE", "true")
    from mlflow.tracking import MlflowClient

    return MlflowClient(tracking_uri=uri)


def _experiment_id(client, name: str) -> str:
    """The id of experiment ``name``, created if missing (by another process meanwhile too)."""
    experiment = client.get_experiment_by_name(name)
    if experiment is not None:
        return experiment.experiment_id
    try:
        return client.create_experiment(name)
    except Exception:  # noqa: BLE001 - a job beside this one created it first
        experiment = client.get_experiment_by_name(name)
        if experiment is None:
            raise
        return experiment.experiment_id


def warn(uri: str, error: BaseException) -> None:
    """The one line a tracking failure costs: what failed, and that the run goes on."""
    text = " ".join(f"{type(error).__name__}: {error}".split())
    if len(text) > WARNING_LENGTH:
        text = text[: WARNING_LENGTH - 3] + "..."
    print(
        f"prr-run: warning: MLflow tracking to {uri} failed ({text}); "
        "the run goes on and writes its files as usual",
        file=sys.stderr,
        flush=True,
    )


def _flatten(tree: Any, prefix: str = "") -> Iterator[tuple[str, Any]]:
    if isinstance(tree, dict):
        for key, value in tree.items():
            yield from _flatten(value, f"{prefix}{key}.")
    else:
        yield prefix[:-1], tree


def config_params(cfg: DictConfig) -> dict[str, str]:
    """The run's config as MLflow params: ``group.key`` -> the value as text.

    Lists are JSON (``[0.05, 0.0, -0.05]``), as in ``summary.csv``; other values as Python
    writes them (``None``, ``True``), as MLflow's own ``log_params`` does. Hydra's node is
    not the run's config and is left out.
    """
    tree = OmegaConf.to_container(cfg, resolve=True)
    tree.pop("hydra", None)
    return {
        key: json.dumps(value) if isinstance(value, list) else str(value)
        for key, value in _flatten(tree)
    }


def metrics_and_tags(metrics: dict[str, Any]) -> tuple[dict[str, float], dict[str, str]]:
    """``metrics.json`` as MLflow metrics (its numbers; ``"inf"``/``"-inf"`` and null, which
    :func:`~prr_experiments.io.write_json` writes for infinities and NaN, as those) and tags
    (its texts and flags: ``status``, ``reason``, ``controller``, ...)."""
    numbers, tags = {}, {}
    for key, value in metrics.items():
        if is_number(value):
            numbers[key] = float(value)
        elif value is None or value in ("inf", "-inf"):
            numbers[key] = math.nan if value is None else float(value)
        elif isinstance(value, str | bool):
            tags[key] = str(value)
    return numbers, tags


def _artifacts(run_dir: Path) -> Iterator[tuple[Path, str | None]]:
    """``(file, artifact folder)`` of each file of ``run_dir`` that is logged."""
    yield run_dir / METRICS_FILE, None
    for pattern in ARTIFACT_PATTERNS:
        for path in sorted(run_dir.glob(pattern)):
            yield path, None
    for name in HYDRA_FILES:
        path = run_dir / ".hydra" / name
        if path.is_file():
            yield path, "hydra"


def _log_values(client, run_id: str, params: dict, metrics: dict, tags: dict) -> None:
    """Params, metrics and tags in as few requests as MLflow's batch limits allow."""
    from mlflow.entities import Metric, Param, RunTag
    from mlflow.utils.validation import MAX_METRICS_PER_BATCH, MAX_PARAMS_TAGS_PER_BATCH

    now = int(time.time() * 1000)
    params_list = [Param(key, value) for key, value in params.items()]
    tags_list = [RunTag(key, value) for key, value in tags.items()]
    metrics_list = [Metric(key, value, now, 0) for key, value in metrics.items()]
    step = MAX_PARAMS_TAGS_PER_BATCH
    for start in range(0, max(len(params_list), len(tags_list)), step):
        client.log_batch(
            run_id, params=params_list[start : start + step], tags=tags_list[start : start + step]
        )
    for start in range(0, len(metrics_list), MAX_METRICS_PER_BATCH):
        client.log_batch(run_id, metrics=metrics_list[start : start + MAX_METRICS_PER_BATCH])


def _parent(sweep_dir: Path | None) -> dict[str, str] | None:
    """What :func:`start_sweep` wrote to ``sweep_dir``; None outside a sweep or without it."""
    if sweep_dir is None:
        return None
    try:
        parent = json.loads((sweep_dir / PARENT_FILE).read_text())
    except (OSError, ValueError):
        return None
    return parent if isinstance(parent, dict) else None


def _overrides(run_dir: Path) -> str:
    try:
        overrides = OmegaConf.load(run_dir / ".hydra" / "overrides.yaml")
    except (OSError, ValueError):
        return ""
    return " ".join(str(item) for item in overrides)


def track_run(
    settings: MlflowSettings,
    cfg: DictConfig,
    run_dir: Path,
    metrics: dict[str, Any],
    started: float,
    sweep_dir: Path | None = None,
) -> str | None:
    """Log one finished job to MLflow; a child of its sweep's parent run inside a sweep.

    Parameters
    ----------
    settings : MlflowSettings
        The run's ``tracking`` node, built.
    cfg : DictConfig
        The run's config (its params).
    run_dir : pathlib.Path
        The job's directory, with its ``metrics.json`` written (its artifacts).
    metrics : dict
        What ``metrics.json`` holds.
    started : float
        When the job started (s since the epoch): the MLflow run's start.
    sweep_dir : pathlib.Path or None
        The sweep's directory, None for a single run.

    Returns
    -------
    str or None
        The MLflow run id; None if tracking failed (one warning line said why) or the sweep's
        parent could not be made (its warning said so).
    """
    parent = _parent(sweep_dir) or {}
    if "failed" in parent:
        return None
    uri = parent.get("tracking_uri") or tracking_uri(settings)
    try:
        client = _client(uri)
        experiment = parent.get("experiment_id") or _experiment_id(
            client, settings.experiment or cfg.experiment_name
        )
        overrides = _overrides(run_dir)
        tags = {"run_dir": str(run_dir.resolve()), "overrides": overrides}
        if "run_id" in parent:
            tags[PARENT_TAG] = parent["run_id"]
        name = (
            f"{run_dir.name}: {overrides}" if sweep_dir is not None and overrides else run_dir.name
        )
        run = client.create_run(
            experiment, start_time=int(started * 1000), tags=tags, run_name=name
        )
        run_id = run.info.run_id
        numbers, labels = metrics_and_tags(metrics)
        _log_values(client, run_id, config_params(cfg), numbers, labels)
        for path, folder in _artifacts(run_dir):
            client.log_artifact(run_id, str(path), folder)
        completed = metrics.get("status") == "completed"
        client.set_terminated(run_id, "FINISHED" if completed else "FAILED")
    except Exception as error:  # noqa: BLE001 - no tracker failure may cost a run its files
        warn(uri, error)
        return None
    return run_id


def start_sweep(settings: MlflowSettings, config: DictConfig, sweep_dir: Path) -> str | None:
    """Make the sweep's parent run and write :data:`PARENT_FILE` for its jobs.

    A resumed sweep (``resume=true``) whose directory already names a parent continues that
    run. On a failure it warns once and writes ``failed``: the jobs then log nothing, instead
    of each waiting for the same tracker and warning again.

    Returns
    -------
    str or None
        The parent's run id; None if tracking failed.
    """
    previous = (_parent(sweep_dir) or {}) if config.resume else {}
    uri = previous.get("tracking_uri") or tracking_uri(settings)
    try:
        client = _client(uri)
        if "run_id" in previous:
            client.update_run(previous["run_id"], status="RUNNING")
            return previous["run_id"]
        experiment = _experiment_id(client, settings.experiment or config.experiment_name)
        tags = {
            "sweep_dir": str(sweep_dir.resolve()),
            "overrides": " ".join(config.hydra.overrides.task),
        }
        run = client.create_run(experiment, tags=tags, run_name=sweep_dir.name)
    except Exception as error:  # noqa: BLE001 - the sweep runs without its tracker
        warn(uri, error)
        write_json(sweep_dir / PARENT_FILE, {"failed": f"{type(error).__name__}: {error}"})
        return None
    record = {"run_id": run.info.run_id, "experiment_id": experiment, "tracking_uri": uri}
    write_json(sweep_dir / PARENT_FILE, record)
    return run.info.run_id


def has_parent(sweep_dir: Path) -> bool:
    """Whether ``sweep_dir`` names a parent run (:func:`start_sweep` made one)."""
    return "run_id" in (_parent(sweep_dir) or {})


def end_sweep(sweep_dir: Path, counts: dict[str, int], report_dir: Path | None) -> None:
    """End the sweep's parent run: its counts of runs (``runs``, ``failed``, ...) as metrics,
    the report's ``summary.csv`` and ``report.md`` as artifacts when there is a report, and
    MLflow status FINISHED (FAILED when a job did not finish). Nothing without a parent."""
    parent = _parent(sweep_dir) or {}
    if "run_id" not in parent:
        return
    uri = parent["tracking_uri"]
    try:
        client = _client(uri)
        run_id = parent["run_id"]
        _log_values(client, run_id, {}, {key: float(n) for key, n in counts.items()}, {})
        for name in ("summary.csv", "report.md") if report_dir is not None else ():
            if (report_dir / name).is_file():
                client.log_artifact(run_id, str(report_dir / name))
        client.set_terminated(run_id, "FAILED" if counts.get("unfinished") else "FINISHED")
    except Exception as error:  # noqa: BLE001 - the sweep's files are all written
        warn(uri, error)
