"""A task module for tests/hydra_plugins/test_launchers.py: importing it records the importing
process's id (in a file named after its parent, the test's process) and takes half a second,
as importing prr-run's task module takes a joblib worker more than a second."""

import os
import tempfile
import time
from pathlib import Path

#: Where a worker of the process with id ``parent`` records that it imported this module.
LOG = "prr-early-import-{parent}.log"

with Path(tempfile.gettempdir(), LOG.format(parent=os.getppid())).open("a") as _log:
    _log.write(f"{os.getpid()}\n")
time.sleep(0.5)


def task(config) -> None:
    """A task function (never called: its module is what the launcher imports early)."""
