"""Many ``prr-run`` command lines in one child process: ``main()``, the console script's entry
point, called once per command line, each in its own working directory with its own exit
status, standard output and standard error (captured at the file descriptors, so Hydra's
log handlers are captured too).

A ``prr-run`` process spends about 4 s starting (numba, scipy, pandas, Hydra); a refusal of a
bad input then takes well under one. The child keeps the test process free of Hydra's global
state (its log handlers, its singletons); a command line that the console script treats
differently from ``main()`` is what ``test_the_console_script_refuses_as_main_does`` checks.

Run as ``python -m tests.cli.one_process < commands.json``: a list of ``[cwd, [arg, ...]]``;
prints a JSON list of ``{"returncode", "stdout", "stderr"}``, one per command line.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
from dataclasses import dataclass
from pathlib import Path


@dataclass(frozen=True)
class Completed:
    """What one command line did (the fields of ``subprocess.CompletedProcess`` a test reads)."""

    returncode: int
    stdout: str
    stderr: str


def run_many(commands: list[tuple[Path, list[str]]], timeout: float = 1200) -> list[Completed]:
    """Run ``prr-run args`` in ``cwd`` for each ``(cwd, args)`` of ``commands`` in one child."""
    payload = json.dumps([[str(cwd), list(args)] for cwd, args in commands])
    process = subprocess.run(
        [sys.executable, "-m", "tests.cli.one_process"],
        input=payload,
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=Path(__file__).resolve().parents[2],
    )
    assert process.returncode == 0, process.stderr
    return [Completed(**result) for result in json.loads(process.stdout.splitlines()[-1])]


def _captured(fd: int, into) -> int:
    saved = os.dup(fd)
    os.dup2(into.fileno(), fd)
    return saved


def _one(cwd: str, args: list[str]) -> dict:
    from prr_experiments.cli.run import main

    out, err = tempfile.TemporaryFile("w+"), tempfile.TemporaryFile("w+")
    sys.stdout.flush()
    sys.stderr.flush()
    saved = (_captured(1, out), _captured(2, err))
    os.chdir(cwd)
    sys.argv = ["prr-run", *args]
    try:
        main()
        code = 0
    except SystemExit as exit_:
        code = exit_.code if isinstance(exit_.code, int) else (0 if exit_.code is None else 1)
    finally:
        sys.stdout.flush()
        sys.stderr.flush()
        os.dup2(saved[0], 1)
        os.dup2(saved[1], 2)
        os.close(saved[0])
        os.close(saved[1])
    out.seek(0)
    err.seek(0)
    return {"returncode": code, "stdout": out.read(), "stderr": err.read()}


if __name__ == "__main__":
    results = [_one(cwd, args) for cwd, args in json.loads(sys.stdin.read())]
    print(json.dumps(results))
