"""Writing run outputs atomically: a temporary file in the same directory, then a rename.

A reader (a sweep report, a user) therefore never sees a half-written ``metrics.json`` or
parquet file; an interrupted run leaves no file that looks complete.
"""

from __future__ import annotations

import json
import math
import os
import tempfile
from collections.abc import Callable
from pathlib import Path

#: Written last by a run: its presence marks a finished run.
METRICS_FILE = "metrics.json"
#: Written by the SLURM launcher for a job that ended without ``metrics.json``.
JOB_FAILURE_FILE = "job_failure.json"


def write_atomic(path: Path, write: Callable[[Path], None]) -> Path:
    """Call ``write(temporary_path)``, then rename the result to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    handle, temporary = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    os.close(handle)
    try:
        write(Path(temporary))
        # mkstemp creates 0600 files; give the result the usual permissions.
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    except BaseException:
        Path(temporary).unlink(missing_ok=True)
        raise
    return path


def write_atomic_named(path: Path, write: Callable[[Path], None]) -> Path:
    """Like :func:`write_atomic`, for writers that choose the format by the file's suffix
    (matplotlib's animation writers): ``write`` gets a path with ``path``'s own name, in a
    temporary folder beside it, and the result is then renamed to ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=path.parent, prefix=f".{path.name}.") as folder:
        temporary = Path(folder) / path.name
        write(temporary)
        os.chmod(temporary, 0o666 & ~_umask())
        os.replace(temporary, path)
    return path


def _umask() -> int:
    umask = os.umask(0)
    os.umask(umask)
    return umask


def _json_safe(value):
    if isinstance(value, float) and not math.isfinite(value):
        return None if math.isnan(value) else ("inf" if value > 0 else "-inf")
    if isinstance(value, dict):
        return {key: _json_safe(item) for key, item in value.items()}
    if isinstance(value, list | tuple):
        return [_json_safe(item) for item in value]
    return value


def write_json(path: Path, data: dict) -> Path:
    """Atomic, indented JSON; non-finite floats become null / "inf"."""
    text = json.dumps(_json_safe(data), indent=2, sort_keys=False) + "\n"
    return write_atomic(path, lambda temporary: temporary.write_text(text))


def write_parquet(path: Path, table) -> Path:
    """Atomic parquet of a :class:`pandas.DataFrame` (without its index) or a
    :class:`pyarrow.Table`."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if isinstance(table, pa.Table):
        return write_atomic(path, lambda temporary: pq.write_table(table, temporary))
    return write_atomic(path, lambda temporary: table.to_parquet(temporary, index=False))


def write_figure(path: Path, figure) -> Path:
    return write_atomic(
        path,
        lambda temporary: figure.savefig(temporary, format="png", dpi=110, bbox_inches="tight"),
    )
