"""prr-run's joblib launcher starts its workers while the sweep is checked: the workers that
imported the task's module early are the ones its launch then runs jobs on."""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from joblib import Parallel, delayed

from hydra_plugins.prr_sweeper._launchers import PrrJoblibLauncher

#: The task's module, imported by the workers only (tests/hydra_plugins/early_import.py).
TASK_MODULE = "tests.hydra_plugins.early_import"


def _task(config) -> None:
    """Stands for a task function of :data:`TASK_MODULE` (whose import this process skips)."""


_task.__module__ = TASK_MODULE


def test_the_workers_started_early_import_the_task_module_and_run_the_launch():
    log = Path(tempfile.gettempdir(), f"prr-early-import-{os.getpid()}.log")
    log.unlink(missing_ok=True)
    launcher = PrrJoblibLauncher(n_jobs=2, prefer="processes", pre_dispatch="2*n_jobs")
    launcher.task_function = _task
    launcher.start_workers()
    launcher._starting.join(timeout=120)
    imported = {int(line) for line in log.read_text().split()}
    log.unlink()
    assert len(imported) == 2  # each worker imported the task's module, once
    ran_on = set(Parallel(**launcher._settings())(delayed(os.getpid)() for _ in range(20)))
    assert ran_on <= imported  # the launch's Parallel reuses those two workers
    assert not log.exists()  # and none of them imports the module again
