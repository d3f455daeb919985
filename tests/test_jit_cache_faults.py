"""Issue 26, item 6: a truncated or corrupted file in the numba cache is recompiled, not a
crash (numba itself raises ``UnpicklingError`` from every later run)."""

import os
import subprocess
import sys

import pytest

PROGRAM = """
from prr_experiments._jit import jit

@jit
def twice(x):
    return 2 * x

print(twice(21))
"""


def _run(tmp_path, debug=False):
    environment = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    if debug:
        environment["NUMBA_DEBUG_CACHE"] = "1"
    return subprocess.run(
        [sys.executable, str(tmp_path / "tiny.py")],
        capture_output=True,
        text=True,
        env=environment,
        timeout=300,
        cwd=tmp_path,
    )


@pytest.mark.parametrize("damage", ["truncate", "garbage"])
@pytest.mark.parametrize("suffix", [".nbi", ".nbc"])
def test_an_unreadable_cache_file_is_compiled_again_and_rewritten(tmp_path, suffix, damage):
    (tmp_path / "tiny.py").write_text(PROGRAM)
    first = _run(tmp_path)
    assert first.returncode == 0 and first.stdout == "42\n", first.stderr
    [cached] = (tmp_path / "cache").rglob(f"tiny.twice-*{suffix}")
    data = cached.read_bytes()
    cached.write_bytes(data[: len(data) // 3] if damage == "truncate" else b"garbage" * 50)
    damaged = _run(tmp_path)
    assert damaged.returncode == 0 and damaged.stdout == "42\n", damaged.stderr
    # The entry was written anew: the next run loads it from the cache.
    again = _run(tmp_path, debug=True)
    assert again.returncode == 0 and again.stdout.endswith("42\n"), again.stderr
    assert "[cache] data loaded from" in again.stdout
