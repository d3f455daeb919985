"""Hydra's basic and joblib launchers with ``prr-run``'s job runner: the same launch (log
lines, job ids, joblib's keys), each job composed by the sweep's precomposed loader and run by
:func:`~._job.execute_sweep_job`.

``hydra/launcher=basic`` (the default) and ``hydra/launcher=joblib`` select Hydra's launchers;
:class:`~.sweeper.PrrSweeper` runs their jobs through these (:func:`lean_launcher`).
"""

import dataclasses
import importlib
import logging
import os
import pickle
import tempfile
import threading
from collections.abc import Callable
from pathlib import Path

import cloudpickle
from hydra._internal.core_plugins.basic_launcher import BasicLauncher
from hydra.core.singleton import Singleton
from hydra.core.utils import JobReturn, configure_log, filter_overrides, setup_globals
from hydra.plugins.launcher import Launcher
from hydra.types import HydraContext, TaskFunction
from hydra_plugins.hydra_joblib_launcher._core import process_joblib_cfg
from hydra_plugins.hydra_joblib_launcher.joblib_launcher import JoblibLauncher
from joblib.externals.loky.process_executor import TerminatedWorkerError
from omegaconf import DictConfig

from hydra_plugins.prr_sweeper._job import execute_sweep_job, set_singletons

log = logging.getLogger(__name__)


class WorkerLost(RuntimeError):
    """A joblib worker process ended abruptly (``kill -9``, out of memory): the jobs that
    were running are lost, and joblib starts no more of the launch's jobs."""


class PrrBasicLauncher(BasicLauncher):
    """Hydra's basic launcher (``BasicLauncher.launch``), with prr-run's job runner."""

    def launch(self, job_overrides, initial_job_idx: int) -> list[JobReturn]:
        setup_globals()
        assert self.hydra_context is not None and self.config is not None
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        Path(str(self.config.hydra.sweep.dir)).mkdir(parents=True, exist_ok=True)
        log.info(f"Launching {len(job_overrides)} jobs locally")
        runs = []
        for index, overrides in enumerate(job_overrides, start=initial_job_idx):
            log.info(f"\t#{index} : {' '.join(filter_overrides(overrides))}")
            runs.append(
                execute_sweep_job(
                    index, list(overrides), self.hydra_context, self.config, self.task_function
                )
            )
            configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        return runs


def joblib_id(config: DictConfig, index: int) -> str:
    """The joblib launcher's job id: ``<job name>_<number>``."""
    return f"{config.hydra.job.name}_{index}"


class _SweepPayload:
    """What every job of one joblib launch shares: its Hydra context (the group compositions
    of all its jobs included), the sweep's config, the task and Hydra's singletons, pickled
    once to a file that each worker reads once; a job carries only the file's path.

    Hydra's joblib launcher sends them with every job: joblib pickles them again for each
    batch of jobs (about 20 ms; a batch is one job of a study) in the one process that feeds
    every worker, and pipes them over.
    """

    def __init__(self, folder: str, shared: tuple) -> None:
        handle, self.path = tempfile.mkstemp(dir=folder, prefix="sweep-", suffix=".pkl")
        with os.fdopen(handle, "wb") as file:
            cloudpickle.dump(shared, file)


#: This worker's unpickled payload of the launch it runs jobs of: path -> its objects.
_RECEIVED: dict = {}
#: The merges this worker kept while composing part of the sweep's check (prefix -> config),
#: for the launch's loader to continue from (:meth:`PrrJoblibLauncher.compose_groups`).
_KEPT_MERGES: dict = {}


def _received(payload: _SweepPayload) -> tuple:
    if payload.path not in _RECEIVED:
        _RECEIVED.clear()  # one launch at a time per worker: keep only the newest
        with open(payload.path, "rb") as file:
            _RECEIVED[payload.path] = pickle.load(file)
    return _RECEIVED[payload.path]


def _compose_in_worker(keys: list, payload: _SweepPayload) -> list:
    """In a joblib worker: the group compositions of ``keys``, None for each that fails (the
    sweep then composes every key itself, for Hydra's errors in its own process)."""
    loader, state = _received(payload)
    set_singletons(state)
    failed = loader.compose_sweep(keys)
    _KEPT_MERGES.update(loader.kept_merges())
    return [None if key in failed else loader.compose_groups(key) for key in keys]


def _execute_joblib_job(index: int, overrides: list, payload: _SweepPayload) -> JobReturn:
    """One job in a joblib worker; what it sends back is :func:`sent_back`."""
    hydra_context, master_config, task_function, state = _received(payload)
    keep = getattr(hydra_context.config_loader, "keep_merges", None)
    if keep is not None and _KEPT_MERGES:
        keep(_KEPT_MERGES)
        _KEPT_MERGES.clear()
    returned = execute_sweep_job(
        index, overrides, hydra_context, master_config, task_function, joblib_id, state
    )
    return sent_back(returned)


def sent_back(returned: JobReturn) -> JobReturn:
    """The job's result as a worker sends it to the sweep: without its configs (``cfg``,
    ``hydra_cfg``), as the SLURM launcher's results are. The sweep reads only each job's
    status and return value; pickling the two configs (the ``hydra`` view drags the whole
    composition along) cost the worker about 5 ms a job and the process that feeds both
    workers about 2.5 ms, as long as a paper run's simulation."""
    return dataclasses.replace(returned, cfg=None, hydra_cfg=None)


def _import(module: str | None) -> None:
    """In a joblib worker: import ``module`` (the task's) ahead of the launch's first job."""
    if module:
        importlib.import_module(module)


class PrrJoblibLauncher(JoblibLauncher):
    """Hydra's joblib launcher (``hydra_joblib_launcher._core.launch``), with prr-run's job
    runner, what the jobs share handed to the workers once (:class:`_SweepPayload`), and its
    workers started while the sweep is checked (:meth:`start_workers`)."""

    _starting: threading.Thread | None = None

    def _settings(self) -> dict:
        """``Parallel``'s arguments: Hydra's launcher config, the backend loky as in Hydra's
        launcher (threads are not safe for Hydra)."""
        joblib_cfg = dict(self.joblib)
        joblib_cfg["backend"] = "loky"
        process_joblib_cfg(joblib_cfg)
        return joblib_cfg

    def start_workers(self) -> None:
        """Start the workers now, in a thread, each importing the task's module (about 1.5 s,
        which the first job waited for): they start while this process checks the sweep.
        ``launch`` then finds them running (loky's executor is reused for the same
        arguments) and waits for this to end first."""
        from joblib import Parallel, delayed, effective_n_jobs

        joblib_cfg = self._settings()
        workers = effective_n_jobs(joblib_cfg.get("n_jobs"))
        module = getattr(self.task_function, "__module__", None)

        def start() -> None:
            try:
                Parallel(**joblib_cfg)(delayed(_import)(module) for _ in range(workers))
            except Exception as error:  # noqa: BLE001 - the launch starts its own workers
                log.debug(f"starting the joblib workers early failed: {error!r}")

        self._starting = threading.Thread(target=start, name="prr-joblib-start", daemon=True)
        self._starting.start()

    def compose_groups(self, loader, keys: list) -> Callable[[], dict]:
        """Start composing the group combinations ``keys`` on the workers (each a share, in a
        thread, the workers started by :meth:`start_workers`); returns what waits for them:
        key -> its ``GroupComposition``, or None where it failed. ``loader``: the sweep's
        :class:`~._composition.PrecomposedConfigLoader`."""
        from joblib import Parallel, delayed, effective_n_jobs

        joblib_cfg = self._settings()
        workers = max(1, min(effective_n_jobs(joblib_cfg.get("n_jobs")), len(keys)))
        shares = [keys[start::workers] for start in range(workers)]
        starting, self._starting = self._starting, None
        composed: dict = {}

        def compose() -> None:
            if starting is not None:
                starting.join()
            with tempfile.TemporaryDirectory(prefix="prr-run-") as folder:
                payload = _SweepPayload(folder, (loader.only([]), Singleton.get_state()))
                try:
                    results = Parallel(**joblib_cfg)(
                        delayed(_compose_in_worker)(share, payload) for share in shares
                    )
                except Exception as error:  # noqa: BLE001 - the sweep composes them itself
                    log.debug(f"composing on the joblib workers failed: {error!r}")
                    return
            for share, compositions in zip(shares, results, strict=True):
                composed.update(zip(share, compositions, strict=True))

        thread = threading.Thread(target=compose, name="prr-joblib-compose", daemon=True)
        thread.start()

        def wait() -> dict:
            thread.join()
            return {key: composed.get(key) for key in keys}

        return wait

    def launch(self, job_overrides, initial_job_idx: int) -> list[JobReturn]:
        from joblib import Parallel, delayed

        setup_globals()
        assert self.config is not None and self.hydra_context is not None
        configure_log(self.config.hydra.hydra_logging, self.config.hydra.verbose)
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        joblib_cfg = self._settings()
        if self._starting is not None:
            self._starting.join()
            self._starting = None
        settings = ",".join(f"{key}={value}" for key, value in joblib_cfg.items())
        log.info(f"Joblib.Parallel({settings}) is launching {len(job_overrides)} jobs")
        log.info(f"Launching jobs, sweep output dir : {sweep_dir}")
        for index, overrides in enumerate(job_overrides):
            log.info(f"\t#{index} : {' '.join(filter_overrides(overrides))}")
        shared = (self.hydra_context, self.config, self.task_function, Singleton.get_state())
        with tempfile.TemporaryDirectory(prefix="prr-run-") as folder:
            payload = _SweepPayload(folder, shared)
            try:
                runs = Parallel(**joblib_cfg)(
                    delayed(_execute_joblib_job)(index, list(overrides), payload)
                    for index, overrides in enumerate(job_overrides, start=initial_job_idx)
                )
            except TerminatedWorkerError as error:
                raise WorkerLost(str(error).split(". ")[0]) from error
        assert all(isinstance(run, JobReturn) for run in runs)
        return runs


def lean_launcher(
    launcher: Launcher,
    hydra_context: HydraContext,
    task_function: TaskFunction,
    config: DictConfig,
) -> Launcher:
    """``launcher``, or for Hydra's own basic and joblib launchers (exactly those classes)
    their subclass here with the same settings, set up like it."""
    # By name: Hydra's plugin scan executes plugin modules again, making new classes.
    name = f"{type(launcher).__module__}.{type(launcher).__qualname__}"
    if name == "hydra._internal.core_plugins.basic_launcher.BasicLauncher":
        launcher = PrrBasicLauncher()
    elif name == "hydra_plugins.hydra_joblib_launcher.joblib_launcher.JoblibLauncher":
        launcher = PrrJoblibLauncher(**launcher.joblib)
    else:
        return launcher
    launcher.setup(hydra_context=hydra_context, task_function=task_function, config=config)
    return launcher
