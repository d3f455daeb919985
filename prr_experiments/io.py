"""Writing run outputs atomically: a temporary file in the same directory, then a rename.

A reader (a sweep report, a user) therefore never sees a half-written ``metrics.json`` or
parquet file; an interrupted run leaves no file that looks complete.
"""

from __future__ import annotations

import contextlib
import fcntl
import json
import math
import os
import re
import tempfile
from collections.abc import Callable, Iterator
from pathlib import Path

#: Written last by a run: its presence marks a finished run.
METRICS_FILE = "metrics.json"
#: Written by the SLURM launcher for a job that ended without ``metrics.json``.
JOB_FAILURE_FILE = "job_failure.json"
#: What :func:`is_folder_name` allows, in words.
FOLDER_NAME = "one folder name (no '/' or '\\', not '', '.' or '..')"


def is_folder_name(name: str) -> bool:
    """Whether ``name`` names one folder inside its parent (a report inside its root): a
    path with a separator, or ``..``, would write elsewhere."""
    return name not in ("", ".", "..") and "/" not in name and "\\" not in name


@contextlib.contextmanager
def folder_lock(folder: Path) -> Iterator[Path]:
    """Hold ``folder``'s lock (``.<name>.lock`` beside it, created as needed) while writing
    the folder's files: two processes writing one report take turns, so its files are all of
    one writer's, the last one's. Yields ``folder``."""
    folder = Path(folder)
    folder.parent.mkdir(parents=True, exist_ok=True)
    lock = folder.parent / f".{folder.name}.lock"
    with lock.open("a") as handle:
        fcntl.flock(handle, fcntl.LOCK_EX)
        try:
            yield folder
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)


def storage_lock(storage: str) -> contextlib.AbstractContextManager:
    """:func:`folder_lock` of an SQLite storage URL's database file (``sqlite:///<file>``),
    nothing for other databases (they take concurrent writers): two processes that create
    one database, or one study in it, at once would both write its first rows."""
    if storage.startswith("sqlite:///") and not storage.startswith("sqlite:///:memory:"):
        return folder_lock(Path(storage.removeprefix("sqlite:///")))
    return contextlib.nullcontext()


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
    except BaseException as error:
        Path(temporary).unlink(missing_ok=True)
        named = _naming(error, path) if isinstance(error, OSError) else error
        if named is error:
            raise
        raise named from error
    return path


def _naming(error: OSError, path: Path) -> OSError:
    """``error`` naming the file that could not be written: a write that fails for a full
    disk or a file size limit names no file, or only the temporary one."""
    if error.filename is not None and not str(error.filename).endswith(".tmp"):
        return error
    number = error.errno
    if number is None:  # pyarrow's errors say it in their text only: "... [errno 27] ..."
        found = re.search(r"\[errno (\d+)\]", str(error))
        number = int(found.group(1)) if found else None
    return OSError(number, os.strerror(number) if number else str(error), str(path))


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


def write_parquet(path: Path, table, dictionary: bool = True) -> Path:
    """Atomic parquet of a :class:`pandas.DataFrame` (without its index) or a
    :class:`pyarrow.Table`; ``dictionary=False``: no dictionary encoding (for columns of
    distinct floats, such as a run's time series, it only costs: a third of the write, and a
    larger file)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    if isinstance(table, pa.Table):
        return write_atomic(
            path, lambda temporary: pq.write_table(table, temporary, use_dictionary=dictionary)
        )
    return write_atomic(
        path,
        lambda temporary: table.to_parquet(temporary, index=False, use_dictionary=dictionary),
    )


def write_figure(path: Path, figure) -> Path:
    return write_atomic(
        path,
        lambda temporary: figure.savefig(temporary, format="png", dpi=110, bbox_inches="tight"),
    )
