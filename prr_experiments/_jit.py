"""The one numba decorator the numeric core uses, and where its compiled code is cached.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the callers' status
checks) instead of raising inside compiled code; ``cache=True``: compiled once per machine.

Numba keys each cached function on its own file only, so a function that calls a jitted
function from another file keeps a stale copy of it when only that other file changes. The
cache therefore lives in a directory named after a hash of the numeric core's source (this
file and the packages holding compiled functions, ``CORE_PACKAGES``;
``~/.cache/prr-experiments/numba-<hash>``, or ``$XDG_CACHE_HOME``): any change to the core
compiles afresh, while a change to the reports or the CLI does not. A ``NUMBA_CACHE_DIR`` set
by the user wins.
"""

import hashlib
import os
from pathlib import Path

# Every package that defines or imports compiled functions; a jitted function may only call
# code from these.
CORE_PACKAGES = ("robot", "control", "sim", "bench")


def _source_hash() -> str:
    package = Path(__file__).parent
    digest = hashlib.sha256(Path(__file__).read_bytes())
    for name in CORE_PACKAGES:
        for path in sorted((package / name).rglob("*.py")):
            digest.update(path.relative_to(package).as_posix().encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def _cache_dir() -> str:
    base = Path(os.environ.get("XDG_CACHE_HOME", Path.home() / ".cache"))
    return str(base / "prr-experiments" / f"numba-{_source_hash()}")


if "NUMBA_CACHE_DIR" not in os.environ:
    os.environ["NUMBA_CACHE_DIR"] = _cache_dir()

import numba  # noqa: E402
from numba import njit  # noqa: E402

# If numba was imported before this module, its config read the environment already.
numba.config.CACHE_DIR = os.environ["NUMBA_CACHE_DIR"]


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
