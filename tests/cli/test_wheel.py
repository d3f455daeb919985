"""conf/ works from a non-editable wheel installed in a fresh venv, run from elsewhere; the
wheel carries every file of conf/ and its build says nothing a user cannot act on."""

import site
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

from tests.cli.conftest import run_cli

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_wheel_in_a_fresh_venv(tmp_path):
    wheels = tmp_path / "wheels"
    build = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "-w", str(wheels), str(ROOT)],
        check=True,
        capture_output=True,
        text=True,
        timeout=600,
    )
    # setuptools warned once for every conf/ folder that pyproject.toml did not declare.
    assert "BuildBackendWarning" not in build.stdout + build.stderr, build.stderr
    wheel = next(wheels.glob("prr_experiments-*.whl"))
    shipped = set(zipfile.ZipFile(wheel).namelist())
    conf = ROOT / "conf"
    files = [path for path in conf.rglob("*") if path.is_file() and "__pycache__" not in path.parts]
    assert len(files) > 80
    missing = [p for p in files if f"prr_experiments/conf/{p.relative_to(conf)}" not in shipped]
    assert not missing, missing
    venv = tmp_path / "fresh"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True, timeout=300)
    python = venv / "bin" / "python"
    subprocess.run(
        [str(python), "-m", "pip", "install", "--quiet", "--no-deps", str(wheel)],
        check=True,
        capture_output=True,
        timeout=600,
    )
    # Dependencies come from this test environment's site-packages (a .pth file adds the
    # directory without running its .pth files, so this checkout's editable install stays out).
    fresh_site = next((venv / "lib").glob("python3*/site-packages"))
    (fresh_site / "dependencies.pth").write_text("\n".join(site.getsitepackages()) + "\n")
    where = subprocess.run(
        [
            str(python),
            "-c",
            "import prr_experiments as p, prr_experiments.conf as c; print(p.__file__, c.__file__)",
        ],
        capture_output=True,
        text=True,
        check=True,
        cwd=tmp_path,
    ).stdout.split()
    assert all(str(venv) in path for path in where), where
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    prr_run = venv / "bin" / "prr-run"
    # The configs composed from the wheel's conf/ (no simulation: the wheel's modules are new
    # files to numba, whose cache is keyed on the source path, and a run would compile the
    # whole core again, two minutes of this test's CPU for nothing about the wheel).
    job = run_cli(
        ["--cfg", "job", "controller=adaptive", "experiment=robustness"], elsewhere, prr_run
    )
    assert job.returncode == 0, job.stderr
    assert "name: adaptive" in job.stdout and "experiment_name: robustness" in job.stdout, (
        job.stdout
    )
    listing = run_cli(["--help"], elsewhere, prr_run).stdout
    assert "trajectory: circle, multisine, paper, paper_eq25_literal, point_to_point" in listing
