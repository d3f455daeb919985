"""Ctrl-C that never lands inside a compiled call.

Python runs a SIGINT handler between two bytecodes of the main thread, wherever that is. A
numba dispatcher runs Python bytecode around the compiled code (typing the arguments, boxing
the result records through their NamedTuple constructors), and a KeyboardInterrupt raised
there leaves the dispatcher's error path with a half-built result: seen as a ``SystemError``
and, in 3 of 20 tries under ``prr-tune``, as a segmentation fault (issue 26). A
KeyboardInterrupt raised in a weak-reference callback (SQLAlchemy's, under optuna) is printed
and dropped, and the Ctrl-C is lost.

So the command lines install :func:`deferring_handler` (in :func:`interruptible`): a Ctrl-C
is recorded, raised at once outside a compiled call, and inside one (:func:`compiled_calls`)
raised as soon as the call returns; inside Optuna's loop, only at the safe points of
:func:`only_at_safe_points`. :func:`raise_if_interrupted` raises a recorded Ctrl-C at a
safe point, which also catches the one a callback swallowed. Without the handler (a notebook,
a test, a worker thread) every function here does nothing, and Ctrl-C behaves as Python's.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Iterator
from contextlib import contextmanager


class _Interrupts:
    """The process's record: compiled calls in progress, and whether a Ctrl-C came."""

    depth = 0
    pending = False


def deferring_handler(signum, frame) -> None:
    """The SIGINT handler: record the Ctrl-C; raise it unless a compiled call is running."""
    _Interrupts.pending = True
    if _Interrupts.depth == 0:
        raise KeyboardInterrupt


def _installed() -> bool:
    return (
        threading.current_thread() is threading.main_thread()
        and signal.getsignal(signal.SIGINT) is deferring_handler
    )


@contextmanager
def interruptible() -> Iterator[None]:
    """Install :func:`deferring_handler` for the block (a command line's whole run, or one
    job in a worker process); the previous handler and a clean record afterwards. Inside
    another such block, or off the main thread (where Python runs no handler), it does
    nothing."""
    if threading.current_thread() is not threading.main_thread() or _installed():
        yield
        return
    previous = signal.signal(signal.SIGINT, deferring_handler)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        _Interrupts.depth = 0
        _Interrupts.pending = False


@contextmanager
def compiled_calls() -> Iterator[None]:
    """A block of compiled calls that a Ctrl-C does not enter: it is raised when the block
    ends (or at a :func:`raise_if_interrupted` inside it)."""
    with only_at_safe_points():
        yield


@contextmanager
def only_at_safe_points() -> Iterator[None]:
    """A block that a Ctrl-C enters only where it says so: a :func:`raise_if_interrupted`
    inside it (or the end of a :func:`compiled_calls` there), else when the block ends.
    ``prr-tune`` runs Optuna's loop so: a KeyboardInterrupt raised into Optuna's own
    bookkeeping after a trial (its ``finally`` that records the trial's state) breaks it
    (``UnboundLocalError: updated_state``, exit status 1 instead of 130), while one raised
    inside the objective is a failed trial that Optuna records and raises on."""
    if not _installed():
        yield
        return
    _Interrupts.depth += 1
    try:
        yield
    finally:
        _Interrupts.depth -= 1
    raise_if_interrupted()


def raise_if_interrupted() -> None:
    """Raise KeyboardInterrupt if a Ctrl-C came (under :func:`interruptible`), even one that
    was raised into a callback which dropped it."""
    if _Interrupts.pending and _installed():
        raise KeyboardInterrupt
