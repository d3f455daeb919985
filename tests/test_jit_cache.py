"""The numba cache key covers every module with compiled code, and nothing else."""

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


def test_cache_key_ignores_reports_but_not_the_core(tmp_path, monkeypatch):
    copy = tmp_path / "prr_experiments"
    for path in PACKAGE.rglob("*.py"):
        target = copy / path.relative_to(PACKAGE)
        target.parent.mkdir(parents=True, exist_ok=True)
        target.write_bytes(path.read_bytes())
    monkeypatch.setattr(_jit, "__file__", str(copy / "_jit.py"))
    before = _jit._source_hash()
    (copy / "reports" / "render.py").write_text("# edited\n")
    assert _jit._source_hash() == before
    (copy / "sim" / "loop.py").write_text("# edited\n")
    assert _jit._source_hash() != before
