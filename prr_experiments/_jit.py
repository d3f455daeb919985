"""The one numba decorator the numeric core uses.

``error_model="numpy"``: a division by zero gives inf/nan (caught by the callers' status
checks) instead of raising inside compiled code; ``cache=True``: compiled once per machine.
"""

from numba import njit


def jit(function):
    """Compile ``function`` in nopython mode with the project's settings."""
    return njit(cache=True, error_model="numpy")(function)
