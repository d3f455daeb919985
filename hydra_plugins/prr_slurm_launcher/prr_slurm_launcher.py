"""The SLURM launcher of ``prr-run`` sweeps (``hydra/launcher=slurm``; needs the optional
extra ``slurm``, hydra-submitit-launcher).

hydra-submitit-launcher's SLURM launcher, with what a sweep on a real cluster needs:

- **progress on the submitting console**: while the jobs run it polls ``squeue`` every
  ``poll_s`` seconds and prints ``progress <done>/<total> runs done, <n> failed; SLURM: <r>
  running, <p> pending`` whenever that changes (the jobs' own progress lines only reach their
  logs);
- **failed SLURM jobs are results, not crashes**: a job that ends without ``metrics.json``
  (cancelled, timed out, out of memory, node failure, failing ``setup`` line) is recorded in
  its run directory as ``job_failure.json`` (status ``job_failed``, the SLURM state and the
  log's path), printed on stderr and listed by the sweep report; the other jobs' results and
  the end-of-sweep report are kept. submitit alone learns of such a job only through
  ``sacct``, which needs SLURM's accounting database; without one it waits forever;
- **resume=true submits only the missing jobs** (not one SLURM job per finished run);
- **a warm numba cache**: with ``warm_cache`` one ``prr-warm`` job runs first and the array
  starts after it (``--dependency=afterany``), so the array's jobs load the compiled core
  instead of each compiling it;
- arrays of at most ``max_array_size`` jobs (SLURM's ``MaxArraySize`` is 1001 by default);
- **each array task runs its job through prr-run's job runner**
  (:func:`hydra_plugins.prr_sweeper._job.execute_sweep_job`): a job whose config cannot be
  composed is its ``invalid_config`` result, as under the basic and joblib launchers. A task
  composes its own config (Hydra's composition, exactly the sweeper's): the sweep's group
  compositions do not travel with every task.
"""

# No `from __future__ import annotations`: Hydra's plugin scan runs this module before it is
# in sys.modules, where dataclasses cannot resolve string annotations.
import math
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from hydra.core.config_store import ConfigStore
from hydra.core.utils import JobReturn, JobStatus
from hydra.types import HydraContext
from hydra_plugins.hydra_submitit_launcher.config import BaseQueueConf, SlurmQueueConf
from hydra_plugins.hydra_submitit_launcher.submitit_launcher import SlurmLauncher
from omegaconf import DictConfig, OmegaConf, open_dict

from hydra_plugins.prr_sweeper._job import execute_sweep_job, failed_job_config
from prr_experiments.cli.callbacks import recorded_total, sweep_progress
from prr_experiments.cli.resume import finished_metrics, objective_value
from prr_experiments.cli.slurm_queue import (
    ENDED_STATES,
    GONE,
    HAS_RESULT,
    LOST,
    RUNNING_STATES,
    wait_for_jobs,
)
from prr_experiments.io import JOB_FAILURE_FILE, METRICS_FILE, write_json
from prr_experiments.overrides import COMPOSITION_ERRORS

JOB_FAILED = "job_failed"


@dataclass
class PrrSlurmQueueConf(SlurmQueueConf):
    """``hydra/launcher=slurm``: submitit's SLURM keys plus this launcher's own.

    Parameters
    ----------
    poll_s : float
        Seconds between two ``squeue`` polls of the submitting process (> 0).
    warm_cache : bool
        Run one ``prr-warm`` job before the array.
    max_array_size : int
        Jobs per SLURM array at most (>= 1); a larger sweep is submitted as several arrays.
    result_wait_s : float
        Seconds to wait for a result file after SLURM says a job ended (a slow shared
        filesystem shows files late), before the job counts as failed (>= 0).
    start_wait_s : float
        Seconds a job may be RUNNING in SLURM before its log file appears (> 0): longer, and
        its launch was lost (a slurmd restarted as the controller sent it); it is cancelled
        and counts as failed, so that ``resume=true`` reruns it.
    """

    _target_: str = "hydra_plugins.prr_slurm_launcher.prr_slurm_launcher.PrrSlurmLauncher"
    poll_s: float = 10.0
    warm_cache: bool = True
    max_array_size: int = 1000
    result_wait_s: float = 15.0
    start_wait_s: float = 300.0


# Named by conf/hydra/launcher/slurm.yaml; stored when Hydra discovers this plugin.
ConfigStore.instance().store(
    group="hydra/launcher", name="prr_slurm", node=PrrSlurmQueueConf, provider="prr-run"
)


def _check(key: str, value, allowed: str, ok: bool) -> None:
    if not ok:
        raise ValueError(f"hydra.launcher.{key} = {value!r} is not allowed: {allowed}")


def _slurm_job_id(config: DictConfig, index: int) -> str:
    """The job id submitit's launcher gives a job: SLURM's, from inside the job."""
    import submitit

    return submitit.JobEnvironment().job_id


@dataclass
class _SweepJob:
    index: int
    overrides: list[str]
    run_dir: Path
    slurm: Any = None  # the submitit job, once submitted
    state: str = "PENDING"


class PrrSlurmLauncher(SlurmLauncher):
    """See the module docstring; the SLURM resources are submitit's keys."""

    def __init__(
        self,
        poll_s: float = 10.0,
        warm_cache: bool = True,
        max_array_size: int = 1000,
        result_wait_s: float = 15.0,
        start_wait_s: float = 300.0,
        **params: Any,
    ) -> None:
        _check("poll_s", poll_s, "a number of seconds > 0", poll_s > 0)
        _check("max_array_size", max_array_size, "an integer >= 1", max_array_size >= 1)
        _check("result_wait_s", result_wait_s, "a number of seconds >= 0", result_wait_s >= 0)
        _check("start_wait_s", start_wait_s, "a number of seconds > 0", start_wait_s > 0)
        super().__init__(**params)
        self.poll_s = float(poll_s)
        self.warm_cache = bool(warm_cache)
        self.max_array_size = int(max_array_size)
        self.result_wait_s = float(result_wait_s)
        self.start_wait_s = float(start_wait_s)

    # -- submission -------------------------------------------------------------------------

    def _executor(self, **extra: Any):
        """A submitit executor with the configured resources (as the parent launcher's)."""
        import submitit

        init_params = {"folder": self.params["submitit_folder"]}
        if "max_num_timeout" in self.params:
            init_params["slurm_max_num_timeout"] = self.params["max_num_timeout"]
        executor = submitit.AutoExecutor(cluster=self._EXECUTOR, **init_params)
        generic = set(OmegaConf.structured(BaseQueueConf).keys())
        params = {
            key if key in generic else f"{self._EXECUTOR}_{key}": value
            for key, value in self.params.items()
            if key not in {"max_num_timeout", "submitit_folder"}
        }
        params.update(extra)
        executor.update_parameters(**params)
        return executor

    def __call__(
        self,
        sweep_overrides: list[str],
        job_dir_key: str,
        job_num: int,
        job_id: str,
        singleton_state: dict,
    ) -> JobReturn:
        """One array task, on its node: the job through prr-run's job runner (submitit's
        ``__call__`` runs Hydra's; the job id is SLURM's, as there)."""
        return execute_sweep_job(
            job_num,
            list(sweep_overrides),
            self.hydra_context,
            self.config,
            self.task_function,
            _slurm_job_id,
            singleton_state=singleton_state,
        )

    def __getstate__(self) -> dict:
        """What every array task unpickles: this launcher without the sweep's compositions
        (192 of them in the robustness study; a task composes the one it needs)."""
        state = dict(self.__dict__)
        context = state.get("hydra_context")
        # By its method, not its class: Hydra's plugin scan executes plugin modules again.
        only = getattr(getattr(context, "config_loader", None), "only", None)
        if only is not None:
            state["hydra_context"] = HydraContext(
                config_loader=only([]), callbacks=context.callbacks
            )
        return state

    def _run_dir(self, sweep_dir: Path, index: int, overrides: list[str]) -> Path:
        """Where job ``index`` writes, as the job runner will compute it."""
        subdir = OmegaConf.to_container(self.config.hydra.sweep, resolve=False)["subdir"]
        if subdir == "${hydra.job.num}":
            return sweep_dir / str(index)
        try:
            config = self.hydra_context.config_loader.load_sweep_config(self.config, overrides)
        except COMPOSITION_ERRORS:
            failed = failed_job_config(self.config, overrides, index)
            return Path(str(failed.hydra.runtime.output_dir))
        with open_dict(config.hydra.job):
            config.hydra.job.num = index
        return sweep_dir / str(config.hydra.sweep.subdir)

    def _submit(self, jobs: list[_SweepJob]) -> str | None:
        """Submit ``jobs`` (after a warm-up job); return the warm-up job's id."""
        from hydra.core.singleton import Singleton

        additional = dict(self.params.get("additional_parameters") or {})
        warm_id = None
        if self.warm_cache:
            from prr_experiments.warm import warm_core

            warm = self._executor(name="prr-warm").submit(warm_core)
            warm_id = warm.job_id
            additional["dependency"] = f"afterany:{warm_id}"
        executor = self._executor(slurm_additional_parameters=additional)
        for start in range(0, len(jobs), self.max_array_size):
            chunk = jobs[start : start + self.max_array_size]
            submitted = executor.map_array(
                self,
                [job.overrides for job in chunk],
                ["hydra.sweep.dir"] * len(chunk),
                [job.index for job in chunk],
                [f"job_id_for_{job.index}" for job in chunk],
                [Singleton.get_state()] * len(chunk),
            )
            for job, slurm_job in zip(chunk, submitted, strict=True):
                job.slurm = slurm_job
        return warm_id

    # -- waiting ----------------------------------------------------------------------------

    def _wait(self, jobs: list[_SweepJob], sweep_dir: Path) -> None:
        """Wait for every job; print the progress line whenever it changes."""
        total = recorded_total(sweep_dir) or len(jobs)
        last_line = None

        def report(states: dict[str, str]) -> None:
            nonlocal last_line
            finished, failed = sweep_progress(sweep_dir)
            lost = sum(state in ENDED_STATES | {GONE, LOST} for state in states.values())
            running = sum(state in RUNNING_STATES for state in states.values())
            pending = len(states) - running - lost - sum(s == HAS_RESULT for s in states.values())
            line = (
                f"prr-run: progress {finished + lost}/{total} runs done, {failed + lost} failed; "
                f"SLURM: {running} running, {pending} pending"
            )
            if line != last_line:
                print(line, flush=True)
                last_line = line

        states = wait_for_jobs(
            [job.slurm for job in jobs],
            self.poll_s,
            self.result_wait_s,
            on_poll=report,
            start_wait_s=self.start_wait_s,
        )
        for job in jobs:
            job.state = states[job.slurm.job_id]

    # -- results ----------------------------------------------------------------------------

    def _failure(self, job: _SweepJob, why: str) -> JobReturn:
        """Record a job that ended without a result; return it as a failed run."""
        reason = (
            f"SLURM job {job.slurm.job_id} {why}; its log: {job.slurm.paths.stderr}; "
            "rerun the sweep with resume=true to run it again"
        )
        write_json(job.run_dir / JOB_FAILURE_FILE, {"status": JOB_FAILED, "reason": reason})
        print(f"prr-run: job {job.index}: {reason}", file=sys.stderr, flush=True)
        return JobReturn(
            overrides=job.overrides,
            working_dir=str(job.run_dir),
            status=JobStatus.COMPLETED,
            _return_value=math.inf,
        )

    def _result(self, job: _SweepJob) -> JobReturn:
        from submitit.core.utils import FailedJobError, UncompletedJobError

        if not job.slurm.paths.result_pickle.exists():
            if job.state == LOST:
                why = (
                    f"was RUNNING in SLURM for more than {self.start_wait_s:g} s but never "
                    f"started (its log {job.slurm.paths.stdout} did not appear: a launch lost "
                    "when the node's slurmd restarted?), so it was cancelled"
                )
            elif job.state == GONE:
                why = (
                    f"left SLURM's queue without writing {METRICS_FILE} (cancelled while "
                    "pending, or purged after MinJobAge)"
                )
            else:
                why = f"ended {job.state} without writing {METRICS_FILE}"
            return self._failure(job, why)
        try:
            return job.slurm.results()[0]
        except (FailedJobError, UncompletedJobError) as error:
            first = str(error).strip().splitlines()[0] if str(error).strip() else repr(error)
            return self._failure(job, f"raised outside the run: {first}")

    def launch(self, job_overrides, initial_job_idx: int) -> list[JobReturn]:
        """Submit the jobs not finished before, wait for all, return one result per job."""
        assert self.config is not None and self.hydra_context is not None
        sweep_dir = Path(str(self.config.hydra.sweep.dir))
        sweep_dir.mkdir(parents=True, exist_ok=True)
        jobs = [
            _SweepJob(index, list(overrides), self._run_dir(sweep_dir, index, list(overrides)))
            for index, overrides in enumerate(job_overrides, start=initial_job_idx)
        ]
        returns: dict[int, JobReturn] = {}
        resume = bool(OmegaConf.select(self.config, "resume", default=False))
        for job in jobs:
            metrics = finished_metrics(job.run_dir / METRICS_FILE) if resume else None
            if metrics is not None:
                print(f"prr-run: job {job.index}: finished before ({metrics['status']}), skipped")
                returns[job.index] = JobReturn(
                    overrides=job.overrides,
                    working_dir=str(job.run_dir),
                    status=JobStatus.COMPLETED,
                    _return_value=objective_value(metrics, self.config.objective),
                )
        to_run = [job for job in jobs if job.index not in returns]
        if to_run:
            for job in to_run:
                (job.run_dir / JOB_FAILURE_FILE).unlink(missing_ok=True)  # of an earlier try
            warm_id = self._submit(to_run)
            arrays = sorted({job.slurm.job_id.split("_")[0] for job in to_run}, key=int)
            print(
                f"prr-run: submitted {len(to_run)} job{'s' * (len(to_run) != 1)} as SLURM array "
                + ", ".join(arrays)
                + (f" after the warm-up job {warm_id} (prr-warm)" if warm_id else ""),
                flush=True,
            )
            self._wait(to_run, sweep_dir)
            for job in to_run:
                returns[job.index] = self._result(job)
        return [returns[job.index] for job in jobs]
