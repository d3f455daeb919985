import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(sys.executable).parent


def run_cli(args, cwd, executable=None, timeout=600):
    """Run ``prr-run`` with ``args`` in ``cwd``; return the completed process."""
    command = [str(executable or BIN / "prr-run"), *args]
    return subprocess.run(command, cwd=cwd, capture_output=True, text=True, timeout=timeout)


@pytest.fixture
def cli(tmp_path):
    def call(*args, **kwargs):
        return run_cli(list(args), cwd=tmp_path, **kwargs)

    call.cwd = tmp_path
    return call
