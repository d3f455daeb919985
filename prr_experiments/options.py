"""What the options of the command-line tools allow (``prr-tune``, ``prr-report``,
``prr-bench``): argparse ``type=`` callables that refuse a bad value while the command line
is read, before any work, in the words of every refusal of the project.

argparse prints the refusal as ``<prog>: error: argument <option>: <value> is not allowed:
<what is allowed>`` and exits with status 2, e.g. ``prr-tune: error: argument
--torque-limit: -1 is not allowed: a number in (0, inf] (N*m; inf: no limit)``. The ranges
are :mod:`prr_experiments.allowed`'s specs, as for the config's keys.
"""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path

from prr_experiments.allowed import Integer, Number
from prr_experiments.io import FOLDER_NAME, is_folder_name

#: The first bytes of every SQLite database file.
_SQLITE_HEADER = b"SQLite format 3\x00"


def _refused(text: str, allowed: str) -> argparse.ArgumentTypeError:
    return argparse.ArgumentTypeError(f"{text} is not allowed: {allowed}")


def integer(spec: Integer) -> Callable[[str], int]:
    """An integer option inside ``spec`` (``"3"``, not ``"3.0"`` or ``"three"``)."""

    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise _refused(text, spec.text) from None
        if not spec.low <= value <= spec.high:
            raise _refused(text, spec.text)
        return value

    return parse


def number(spec: Number, inf_means: str = "") -> Callable[[str], float]:
    """A number option inside ``spec``; with ``inf_means`` (what ``inf`` stands for there),
    ``inf`` is allowed too, as the top of the range."""
    allowed = spec.text
    if inf_means:
        unit = f"{spec.unit}; " if spec.unit else ""
        bare = allowed.removesuffix(f" ({spec.unit})") if spec.unit else allowed
        allowed = f"{bare.replace('inf)', 'inf]')} ({unit}inf: {inf_means})"

    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise _refused(text, allowed) from None
        if inf_means and value == math.inf:
            return value
        if not spec.holds(value):
            raise _refused(text, allowed)
        return value

    return parse


def folder(text: str) -> Path:
    """A folder to write into: it may not exist yet, but must not be a file."""
    path = Path(text)
    if path.exists() and not path.is_dir():
        raise _refused(text, "a folder (this is a file)")
    for parent in path.parents:
        if parent.exists() and not parent.is_dir():
            raise _refused(text, f"a folder ({parent} is a file)")
    return path


def existing_folder(text: str) -> Path:
    """A folder that exists (one to read)."""
    path = Path(text)
    if not path.is_dir():
        why = "this is a file" if path.exists() else "it does not exist"
        raise _refused(text, f"an existing folder ({why})")
    return path


def output_file(text: str) -> Path:
    """A file to write: not a folder, and none of its parents a file."""
    path = Path(text)
    if path.is_dir():
        raise _refused(text, "a file name (this is a folder)")
    folder(str(path.parent))
    return path


def folder_name(inside: str) -> Callable[[str], str]:
    """A folder's name inside the folder that the option ``inside`` gives (never outside)."""

    def parse(text: str) -> str:
        if not is_folder_name(text):
            raise _refused(repr(text), f"{FOLDER_NAME}, the report's folder inside {inside}")
        return text

    return parse


def sqlite_storage(text: str) -> str:
    """An Optuna storage URL: ``sqlite:///<file>`` (a file that is not a folder, and an
    SQLite database if it exists and is not empty), or any other database URL
    (``postgresql://...``), which the database checks."""
    allowed = "a database URL such as sqlite:///outputs/tune.db"
    if "://" not in text:
        raise _refused(text, allowed)
    if not text.startswith("sqlite:///") or text.startswith("sqlite:///:memory:"):
        return text
    path = Path(text.removeprefix("sqlite:///"))
    if path.is_dir():
        raise _refused(text, f"{allowed} ({path} is a folder)")
    folder(str(path.parent))
    if path.is_file() and path.stat().st_size:
        with path.open("rb") as file:
            if file.read(len(_SQLITE_HEADER)) != _SQLITE_HEADER:
                raise _refused(text, f"{allowed} ({path} is not an SQLite database)")
    return text
