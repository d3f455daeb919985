"""One job of a ``prr-run`` sweep, for every launcher (basic, joblib, SLURM): its config from
the sweep's :class:`~._composition.PrecomposedConfigLoader`, then :func:`run_job`.

:func:`run_job` does what ``hydra.core.utils.run_job`` (Hydra 1.3) does, in the same order and
with the same files, callbacks and :class:`~hydra.core.utils.JobReturn`, but cheaper where
Hydra copies and serializes more than a job needs (measured per job of a serial value sweep,
``prr-bench``'s ``sweep_job_total_overhead_ms``; docs in README, "Sweeps"):

- no copy of the ``hydra`` node for :class:`~hydra.core.hydra_config.HydraConfig` and the
  JobReturn's ``hydra_cfg`` (Hydra deep-copies it three times): they hold the job's own,
  read-only node;
- the task's config (the job's without ``hydra``) from the group composition's task part
  (:meth:`._composition.PrecomposedConfigLoader.load_job_configs`), or copied by pickling,
  not ``copy.deepcopy``;
- ``.hydra/config.yaml`` and ``hydra.yaml`` from :class:`~._config_text.ConfigText` (the
  same text, each unchanged item rendered once per worker).

A job whose config cannot be composed records that as its result (``invalid_config`` in
``metrics.json``, the reason in the project's words) instead of failing the sweep.
"""

import copy
import math
import os
import sys
from collections.abc import Callable
from pathlib import Path

from hydra import version
from hydra._internal.deprecation_warning import deprecation_warning
from hydra.conf import HydraConf
from hydra.core.hydra_config import HydraConfig
from hydra.core.plugins import Plugins
from hydra.core.singleton import Singleton
from hydra.core.utils import (
    JobReturn,
    JobRuntime,
    JobStatus,
    _flush_loggers,
    configure_log,
    env_override,
    setup_globals,
)
from hydra.types import HydraContext, TaskFunction
from omegaconf import DictConfig, OmegaConf, flag_override, open_dict, read_write
from omegaconf.basecontainer import BaseContainer

from hydra_plugins.prr_sweeper._config_text import ConfigText
from hydra_plugins.prr_sweeper._groups import frozen, thawed
from prr_experiments.io import METRICS_FILE, write_json
from prr_experiments.overrides import COMPOSITION_ERRORS, explain

#: Unchanged items of the .hydra files, rendered once per process (a pure function's memo).
_TEXT = ConfigText()

#: How a job's ``hydra.job.id`` is made from its config and number (each launcher has its own).
JobId = Callable[[DictConfig, int], object]


def number_id(config: DictConfig, index: int) -> int:
    """The basic launcher's job id: the job's number."""
    return index


def execute_sweep_job(
    index: int,
    overrides: list[str],
    hydra_context: HydraContext,
    master_config: DictConfig,
    task_function: TaskFunction,
    job_id: JobId = number_id,
    singleton_state: dict | None = None,
) -> JobReturn:
    """Compose job ``index`` of a sweep and run it.

    Parameters
    ----------
    index : int
        The job's number in the sweep (``hydra.job.num``).
    overrides : list of str
        The job's overrides, as the sweeper made them.
    hydra_context : HydraContext
        Its config loader composes the job (the sweep's precomposed loader).
    master_config : DictConfig
        The sweep's own config.
    task_function : callable
        The task (``prr-run``'s ``hydra_main``).
    job_id : callable
        ``(config, index) -> hydra.job.id``.
    singleton_state : dict, optional
        Hydra's singletons from the launching process (a worker process sets them first).

    Returns
    -------
    JobReturn
        The job's result; a job that cannot be composed returns ``inf`` (see
        :func:`record_invalid_job`).
    """
    if singleton_state is not None:
        set_singletons(singleton_state)
    setup_globals()
    loader = hydra_context.config_loader
    try:
        if hasattr(loader, "load_job_configs"):  # the sweep's precomposed loader
            config, task_cfg = loader.load_job_configs(master_config, list(overrides))
        else:
            config, task_cfg = loader.load_sweep_config(master_config, list(overrides)), None
    except COMPOSITION_ERRORS as error:
        return record_invalid_job(hydra_context, master_config, overrides, index, error)
    with open_dict(config):
        config.hydra.job.id = job_id(config, index)
        config.hydra.job.num = index
    return run_job(hydra_context, task_function, config, task_cfg=task_cfg)


def set_singletons(state: dict) -> None:
    """``Singleton.set_state(state)`` (what a launcher's worker does before each job), keeping
    this process's ``Plugins``: the state leaves it out, and ``set_state`` then scans every
    plugin package again (0.06-0.14 s, executing every plugin module once more) for the same
    plugins."""
    plugins = Singleton._instances.get(Plugins)
    if plugins is None:
        Singleton.set_state(state)
        return
    instances = state["instances"]
    instances[Plugins] = plugins
    Singleton._instances = instances
    BaseContainer._resolvers = copy.deepcopy(state["omegaconf_resolvers"])


def run_job(
    hydra_context: HydraContext,
    task_function: TaskFunction,
    config: DictConfig,
    job_dir_key: str = "hydra.sweep.dir",
    job_subdir_key: str | None = "hydra.sweep.subdir",
    task_cfg: DictConfig | None = None,
) -> JobReturn:
    """``hydra.core.utils.run_job`` of one composed job (see the module docstring);
    ``task_cfg``: the task's config, if made already (else copied from ``config``)."""
    callbacks = hydra_context.callbacks
    old_cwd = os.getcwd()
    orig_hydra_cfg = HydraConfig.instance().cfg
    hydra_cfg = _hydra_view(config)
    HydraConfig.instance().cfg = hydra_cfg
    output_dir = str(OmegaConf.select(config, job_dir_key))
    if job_subdir_key is not None:
        output_dir = os.path.join(output_dir, str(OmegaConf.select(config, job_subdir_key)))
    with read_write(config.hydra.runtime), open_dict(config.hydra.runtime):
        config.hydra.runtime.output_dir = os.path.abspath(output_dir)
    chdir = None
    try:
        ret = JobReturn()
        task_cfg = _without_hydra(config) if task_cfg is None else task_cfg
        ret.cfg = task_cfg
        ret.hydra_cfg = hydra_cfg
        ret.overrides = OmegaConf.to_container(config.hydra.overrides.task)
        Path(output_dir).mkdir(parents=True, exist_ok=True)
        chdir = _chdir(hydra_cfg.hydra.job.chdir)
        if chdir:
            os.chdir(output_dir)
            ret.working_dir = output_dir
        else:
            ret.working_dir = os.getcwd()
        configure_log(config.hydra.job_logging, config.hydra.verbose)
        if config.hydra.output_subdir is not None:
            _write_hydra_files(config, task_cfg, hydra_cfg)
        _run_task(ret, callbacks, task_function, config, task_cfg, hydra_cfg)
        ret.task_name = JobRuntime.instance().get("name")
        _flush_loggers()
        callbacks.on_job_end(config=config, job_return=ret)
        return ret
    finally:
        HydraConfig.instance().cfg = orig_hydra_cfg
        if chdir:
            os.chdir(old_cwd)


def _run_task(ret, callbacks, task_function, config, task_cfg, hydra_cfg) -> None:
    with env_override(hydra_cfg.hydra.job.env_set):
        callbacks.on_job_start(config=config, task_function=task_function)
        try:
            ret.return_value = task_function(task_cfg)
            ret.status = JobStatus.COMPLETED
        except Exception as error:  # noqa: BLE001 - Hydra's contract: the JobReturn holds it
            ret.return_value = error
            ret.status = JobStatus.FAILED


def _hydra_view(config: DictConfig) -> DictConfig:
    """What ``HydraConfig.set_config(config)`` sets: a config holding only ``hydra``, that node
    read-only and parented to ``config`` (its interpolations resolve there); here the job's
    own node rather than Hydra's deep copy of it (nothing writes to it: it is read-only)."""
    assert issubclass(OmegaConf.get_type(config, "hydra"), HydraConf)
    OmegaConf.set_readonly(config.hydra, True)
    view = DictConfig({}, parent=config._get_parent())
    with flag_override(view, "no_deepcopy_set_nodes", True):
        view["hydra"] = config.hydra
    view.hydra._set_parent(config)
    return view


def _without_hydra(config: DictConfig) -> DictConfig:
    """Hydra's ``copy.deepcopy(config)`` without ``hydra``, copied by pickling (the same
    copy, about three times faster)."""
    task_cfg = thawed(frozen(config))
    with read_write(task_cfg), open_dict(task_cfg):
        del task_cfg["hydra"]
    return task_cfg


def _chdir(chdir: bool | None) -> bool:
    """``hydra.job.chdir`` as Hydra reads it (unset: no change of directory from 1.2 on)."""
    if chdir is None and version.base_at_least("1.2"):
        return False
    if chdir is None:
        url = "https://hydra.cc/docs/1.2/upgrades/1.1_to_1.2/changes_to_job_working_dir/"
        message = (
            "Future Hydra versions will no longer change working directory at job runtime by "
            f"default.\nSee {url} for more information."
        )
        deprecation_warning(message=message, stacklevel=2)
        return True
    return bool(chdir)


def _write_hydra_files(config: DictConfig, task_cfg: DictConfig, hydra_cfg: DictConfig) -> None:
    """``config.yaml``, ``hydra.yaml`` and ``overrides.yaml``, as Hydra writes them."""
    folder = Path(config.hydra.runtime.output_dir) / Path(config.hydra.output_subdir)
    folder.mkdir(parents=True, exist_ok=True)
    texts = {
        "config.yaml": _TEXT.to_yaml(task_cfg),
        "hydra.yaml": _TEXT.to_yaml(hydra_cfg),
        "overrides.yaml": OmegaConf.to_yaml(config.hydra.overrides.task),
    }
    for name, text in texts.items():
        with open(folder / name, "w", encoding="utf-8") as file:
            file.write(text)


def record_invalid_job(
    hydra_context: HydraContext,
    master_config: DictConfig,
    overrides: list[str],
    index: int,
    error: BaseException,
) -> JobReturn:
    """A job whose config cannot be composed: its result is ``invalid_config``.

    Its directory gets ``metrics.json`` (status ``invalid_config``, the reason as
    :func:`prr_experiments.overrides.explain` words it), ``.hydra/overrides.yaml`` and an
    empty ``.hydra/config.yaml`` (``{}``: there is no config), so that the sweep report lists
    it with its overrides and reason; the callbacks see it end like any other job.
    """
    reason = explain(error)
    config = failed_job_config(master_config, overrides, index)
    run_dir = Path(config.hydra.runtime.output_dir)
    if config.hydra.output_subdir is not None:
        folder = run_dir / str(config.hydra.output_subdir)
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "overrides.yaml").write_text(OmegaConf.to_yaml(list(overrides)))
        (folder / "config.yaml").write_text("{}\n")
    write_json(run_dir / METRICS_FILE, {"status": "invalid_config", "reason": reason})
    print(f"prr-run: job {run_dir.name}: invalid config: {reason}", file=sys.stderr, flush=True)
    ret = JobReturn(overrides=list(overrides), working_dir=os.getcwd(), status=JobStatus.COMPLETED)
    ret.return_value = math.inf
    ret.task_name = JobRuntime.instance().get("name")
    hydra_context.callbacks.on_job_end(config=config, job_return=ret)
    return ret


def failed_job_config(master_config: DictConfig, overrides: list[str], index: int) -> DictConfig:
    """The sweep's config as job ``index`` (number, overrides, output directory): what a job
    that cannot be composed is recorded with. Its directory is ``hydra.sweep.subdir`` of that,
    the job's number where the subdirectory names something the job would have composed."""
    config = copy.deepcopy(master_config)
    with read_write(config.hydra), open_dict(config.hydra):
        config.hydra.job.num = index
        config.hydra.job.id = index
        config.hydra.overrides.task = list(overrides)
        try:
            subdir = str(OmegaConf.select(config, "hydra.sweep.subdir"))
        except COMPOSITION_ERRORS:
            subdir = str(index)
        output_dir = os.path.join(str(config.hydra.sweep.dir), subdir)
        config.hydra.runtime.output_dir = os.path.abspath(output_dir)
    return config
