"""A task module for tests/hydra_plugins/test_launchers.py, imported only by the joblib workers
it starts: importing it records the worker's process id (in a file named after its parent, the
test's process) and takes half a second, as importing prr-run's task module takes a worker more
than a second."""

import os
import tempfile
import time
from pathlib import Path

with Path(tempfile.gettempdir(), f"prr-early-import-{os.getppid()}.log").open("a") as _log:
    _log.write(f"{os.getpid()}\n")
time.sleep(0.5)
