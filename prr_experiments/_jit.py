"""The one numba decorator the numeric core uses, and where its compiled code is cached.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the callers' status
checks) instead of raising inside compiled code; ``cache=True``: compiled once per machine.

Numba keys each cached function on its own file only, so a function that calls a jitted
function from another file keeps a stale copy of it when only that other file changes. The
cache therefore lives in a directory named after a hash of the numeric core's source (this
file and the packages holding compiled functions, ``CORE_PACKAGES``;
``~/.cache/prr-experiments/numba-<hash>``, or ``$XDG_CACHE_HOME``): any change to the core
compiles afresh, while a change to the reports or the CLI does not. The hash is of each file's
syntax tree without its docstrings (comments and layout are not in it), so editing only those
keeps the cache (numba still recompiles the functions of the edited file itself: it checks each
function's own file, and what it keeps elsewhere is the same code). A ``NUMBA_CACHE_DIR`` set by
the user wins.

When that directory holds no compiled code yet, the first compilation of the process says so on
stderr (one line: what is happening and about how long it takes).
"""

import ast
import hashlib
import os
import sys
from pathlib import Path

# Every package that defines or imports compiled functions; a jitted function may only call
# code from these.
CORE_PACKAGES = ("robot", "control", "sim", "bench")


def _code_of(source: bytes) -> bytes:
    """What a module's source compiles to, for the cache key: its syntax tree without the
    docstrings of the module, classes and functions (comments and layout are not in a tree)."""
    tree = ast.parse(source)
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                if isinstance(body[0].value.value, str):
                    node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree).encode()


def _core_files() -> list[tuple[str, bytes]]:
    package = Path(__file__).parent
    files = [("_jit.py", Path(__file__).read_bytes())]
    for name in CORE_PACKAGES:
        for path in sorted((package / name).rglob("*.py")):
            files.append((path.relative_to(package).as_posix(), path.read_bytes()))
    return files


def _syntax_hash(files: list[tuple[str, bytes]]) -> str:
    digest = hashlib.sha256(_code_of(files[0][1]))
    for name, source in files[1:]:
        digest.update(name.encode())
        digest.update(_code_of(source))
    return digest.hexdigest()[:16]


def _source_hash() -> str:
    """The hash of the core's syntax trees (:func:`_code_of`), remembered under the hash of its
    bytes: parsing the ~60 core files cost every process 0.4 s at import (every command line,
    every refusal of a bad input), hashing their bytes costs a few ms."""
    files = _core_files()
    raw = hashlib.sha256()
    for name, source in files:
        raw.update(name.encode() + b"\0" + source + b"\0")
    memo = _cache_base() / "source-hashes" / raw.hexdigest()[:32]
    try:
        known = memo.read_text()
        if len(known) == 16:
            return known
    except OSError:
        pass
    syntax = _syntax_hash(files)
    try:  # a memo that cannot be written only costs the parse next time
        memo.parent.mkdir(parents=True, exist_ok=True)
        partial = memo.with_suffix(f".{os.getpid()}.tmp")
        partial.write_text(syntax)
        os.replace(partial, memo)
    except OSError:
        pass
    return syntax


def _cache_base() -> Path:
    return Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache")) / "prr-experiments"


def _cache_dir() -> str:
    return str(_cache_base() / f"numba-{_source_hash()}")


if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = _cache_dir()

import numba  # noqa: E402
from numba import njit  # noqa: E402
from numba.core import event as numba_event  # noqa: E402
from numba.core.caching import IndexDataCacheFile  # noqa: E402

# If numba was imported before this module, its config read the environment already.
numba.config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]

#: The line printed on stderr when the first compilation starts in an empty cache.
FIRST_COMPILE_MESSAGE = (
    "prr-experiments: compiling the numeric core into {cache} (first run of this version of "
    "the core: about a minute of CPU time per control law; later runs load it in a second)"
)


def _cache_is_empty(cache: str) -> bool:
    """True if ``cache`` holds no numba index file (``*.nbi``) yet."""
    return not any(Path(cache).rglob("*.nbi"))


class _FirstCompileNotice(numba_event.Listener):
    """Prints :data:`FIRST_COMPILE_MESSAGE` once, when the first compilation starts."""

    def __init__(self, cache: str):
        self.cache = cache
        self.printed = False

    def on_start(self, event):
        if not self.printed:
            self.printed = True
            print(FIRST_COMPILE_MESSAGE.format(cache=self.cache), file=sys.stderr, flush=True)

    def on_end(self, event):
        pass


if _cache_is_empty(numba.config.CACHE_DIR):
    numba_event.register("numba:compile", _FirstCompileNotice(numba.config.CACHE_DIR))


def _or_miss(read, miss):
    """numba's cache ``read``, with an unreadable file (truncated by a killed process or a
    full disk, corrupted) a cache miss: numba then compiles and writes the entry anew, as it
    does for a stale one, instead of raising ``UnpicklingError`` from every run."""

    def read_or_miss(*args):
        try:
            return read(*args)
        except Exception:  # noqa: BLE001 - any unreadable entry: compile, never crash
            return miss

    return read_or_miss


IndexDataCacheFile._load_index = _or_miss(IndexDataCacheFile._load_index, {})
IndexDataCacheFile.load = _or_miss(IndexDataCacheFile.load, None)


#: The compile options of every compiled function (``error_model="numpy"``: see above); an
#: ``overload`` that stands for one takes the same.
JIT_OPTIONS = {"error_model": "numpy"}


def jit(function=None, *, inline: bool = False, parallel: bool = False):
    """Compile ``function`` in nopython mode with the project's settings.

    ``inline=True`` inlines it into its callers at numba's level (``inline="always"``);
    ``parallel=True`` runs its ``numba.prange`` loops on numba's threads.
    """
    options = {"cache": True, **JIT_OPTIONS}
    if inline:
        options["inline"] = "always"
    if parallel:
        options["parallel"] = True
    if function is None:
        return lambda wrapped: njit(**options)(wrapped)
    return njit(**options)(function)
