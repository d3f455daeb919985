"""A small real sweep (A-S, plain adaptive, PD on the paper move) that tests copy and corrupt."""

import shutil
import subprocess

import pytest

from tests.cli.conftest import BIN, run_cli

CONTROLLERS = ("as", "adaptive", "pd")


@pytest.fixture(scope="session")
def small_sweep(tmp_path_factory):
    """The sweep directory of ``prr-run --multirun controller=as,adaptive,pd`` (no report):
    jobs 0, 1, 2 in that controller order. Read-only: copy it with :func:`sweep_copy`."""
    root = tmp_path_factory.mktemp("small_sweep")
    process = run_cli(
        [
            "--multirun",
            f"controller={','.join(CONTROLLERS)}",
            "report.enabled=false",
            f"hydra.sweep.dir={root}/sweep",
        ],
        cwd=root,
    )
    assert process.returncode == 0, process.stderr
    return root / "sweep"


@pytest.fixture
def sweep_copy(small_sweep, tmp_path):
    """A private copy of :func:`small_sweep`, free to corrupt."""
    return shutil.copytree(small_sweep, tmp_path / "sweep")


def run_report(sweep_dir, out_root, *args, cwd=None):
    """Run the ``prr-report`` executable; return the completed process."""
    return subprocess.run(
        [str(BIN / "prr-report"), str(sweep_dir), "--out-root", str(out_root), *args],
        capture_output=True,
        text=True,
        cwd=cwd or out_root.parent,
        timeout=300,
    )
