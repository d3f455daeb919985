"""The numba cache key covers every module with compiled code, and nothing else."""

import os
import subprocess
import sys
from pathlib import Path

import prr_experiments
from prr_experiments import _jit

PACKAGE = Path(prr_experiments.__file__).parent


def test_every_module_with_compiled_code_is_in_the_cache_key():
    outside = []
    for path in PACKAGE.rglob("*.py"):
        relative = path.relative_to(PACKAGE)
        text = path.read_text()
        uses_numba = "_jit import" in text or "import numba" in text
        if uses_numba and relative.parts[0] not in (*_jit.CORE_PACKAGES, "_jit.py"):
            outside.append(str(relative))
    assert outside == []


def _copy_of_the_package(tmp_path, monkeypatch) -> Path:
    copy = tmp_path / "prr_experiments"
    for path in PACKAGE.rglob("*.py"):
        target = copy / path.relative_to(PACKAGE)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(path.read_bytes())
    monkeypatch.setattr(_jit, "__file__", str(copy / "_jit.py"))
    return copy


def test_cache_key_ignores_reports_but_not_the_core(tmp_path, monkeypatch):
    copy = _copy_of_the_package(tmp_path, monkeypatch)
    before = _jit._source_hash()
    (copy / "reports" / "render.py").write_text("# edited\n")
    assert _jit._source_hash() == before
    (copy / "sim" / "loop.py").write_text("# edited\n")
    assert _jit._source_hash() != before


def test_cache_key_ignores_docstrings_comments_and_layout_but_not_code(tmp_path, monkeypatch):
    loop = _copy_of_the_package(tmp_path, monkeypatch) / "sim" / "loop.py"
    before = _jit._source_hash()
    source = loop.read_text()
    edited = source.replace('"""The compiled sampled-data closed loop', '"""Edited: the loop', 1)
    edited = edited.replace(
        "    n = references.pose.shape[0]\n", "    n = references.pose.shape[0]  # n\n\n"
    )
    assert edited.count("Edited") == 1 and "# n\n\n" in edited
    loop.write_text(edited)
    assert _jit._source_hash() == before
    loop.write_text(edited.replace("for k in range(n):", "for k in range(n - 1):", 1))
    assert _jit._source_hash() != before


def _run_in(cache: Path) -> str:
    code = (
        "import numpy as np\nfrom prr_experiments.robot.kinematics import det3\ndet3(np.eye(3))\n"
    )
    environment = dict(os.environ, NUMBA_CACHE_DIR=str(cache))
    done = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, env=environment, check=True
    )
    return done.stderr


def test_the_first_compilation_into_an_empty_cache_says_so_once(tmp_path):
    message = "prr-experiments: compiling the numeric core into "
    first = _run_in(tmp_path)
    assert first.count(message) == 1
    assert str(tmp_path) in first
    assert message not in _run_in(tmp_path)
