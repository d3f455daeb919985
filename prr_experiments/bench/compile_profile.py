"""What each compiled entry point costs to compile:
``python -m prr_experiments.bench.compile_profile [--json PATH] [SCENARIO ...]``.

Each scenario of :data:`SCENARIOS` runs in a child process with an empty ``NUMBA_CACHE_DIR``,
after the scenarios before it in the same child (so a scenario's cost is what it adds to the
paper run's, as in a study job that starts from a warm paper core it does not have). Inside the
child every numba compilation is recorded (numba's ``numba:compile`` event) with the
process's CPU time (``time.process_time``) at its start and end: a dispatcher compiled from
Python (an *entry point*) gets its inclusive CPU seconds, and every function compiled while it
compiles (a plain ``jit`` callee, an overload such as the controller step) its own exclusive
share. CPU time, not wall time: on a shared machine the wall time of a compile is inflated by
whatever else runs, its CPU time much less so.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

#: name -> prr-run overrides, run one after another in one child process.
SCENARIOS = (
    ("paper", ()),
    ("effects", ("friction=lugre", "disturbance=white_noise", "actuator=lag")),
    ("replicates", ("sim.replicates=2",)),
    ("replicates_parallel", ("sim.replicates=2", "sim.threads=2")),
    ("pd", ("controller=pd",)),
    ("lyapunov", ("controller.variant=lyapunov",)),
)


def _child(names: list[str]) -> dict:
    """Run the scenarios ``names`` in this (fresh) process; their compile records."""
    from numba.core import event

    records = []
    stack = []

    class Recorder(event.Listener):
        def on_start(self, ev):
            stack.append((ev.data["dispatcher"], time.process_time(), len(records)))
            records.append(None)

        def on_end(self, ev):
            dispatcher, start, slot = stack.pop()
            spent = time.process_time() - start
            name = f"{dispatcher.py_func.__module__}.{dispatcher.py_func.__qualname__}"
            records[slot] = {"name": name, "depth": len(stack), "inclusive_s": spent}

    start = time.process_time()
    from prr_experiments.experiment import load_config, run_experiment

    out = {"import_cpu_s": time.process_time() - start, "scenarios": {}}
    chosen = dict(SCENARIOS)
    with event.install_listener("numba:compile", Recorder()):
        for name in names:
            first = len(records)
            start = time.process_time()
            run_experiment(load_config(["output.figures=false", *chosen[name]]))
            out["scenarios"][name] = {
                "cpu_s": time.process_time() - start,
                "compiles": _exclusive(records[first:]),
            }
    return out


def _exclusive(records: list[dict]) -> list[dict]:
    """Each record with its exclusive CPU seconds (its inclusive time less its children's)."""
    for index, record in enumerate(records):
        children = 0.0
        for other in records[index + 1 :]:
            if other["depth"] <= record["depth"]:
                break
            if other["depth"] == record["depth"] + 1:
                children += other["inclusive_s"]
        record["exclusive_s"] = record["inclusive_s"] - children
    return records


def compile_profile(names: tuple[str, ...] | None = None) -> dict:
    """Run the scenarios ``names`` (default all of :data:`SCENARIOS`) in one child process with
    an empty numba cache; their compile records and the child's CPU time
    (``getrusage(RUSAGE_CHILDREN)``, s)."""
    names = [name for name, _ in SCENARIOS] if names is None else list(names)
    known = [name for name, _ in SCENARIOS]
    for name in names:
        if name not in known:
            raise ValueError(f"scenario {name!r} is not allowed; allowed: {', '.join(known)}")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    with tempfile.TemporaryDirectory() as cache:
        environment = dict(os.environ, NUMBA_CACHE_DIR=cache)
        process = subprocess.run(
            [sys.executable, "-m", "prr_experiments.bench.compile_profile", "--child", *names],
            capture_output=True,
            text=True,
            env=environment,
            check=True,
        )
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = json.loads(process.stdout.splitlines()[-1])
    out["child_cpu_s"] = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return out


def profile_table(profile: dict, least: float = 0.5) -> str:
    """The profile as text: per scenario its CPU seconds, its entry points (inclusive) and
    the compiled functions under them taking at least ``least`` s (exclusive)."""
    child, imports = profile["child_cpu_s"], profile["import_cpu_s"]
    lines = [f"child process CPU {child:.1f} s (imports {imports:.1f} s)"]
    for name, scenario in profile["scenarios"].items():
        lines.append(f"\n{name}: {scenario['cpu_s']:.1f} s CPU")
        for record in scenario["compiles"]:
            if record["depth"] == 0:
                lines.append(f"  {record['inclusive_s']:7.2f}  {record['name']}")
            elif record["exclusive_s"] >= least:
                indent = "  " * record["depth"]
                lines.append(f"  {indent}{record['exclusive_s']:7.2f}  (own) {record['name']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    """Print the profile of the scenarios named (default all), or, with ``--child``, be the
    child process that records them (its JSON on stdout)."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="*", help=f"of {', '.join(n for n, _ in SCENARIOS)}")
    parser.add_argument("--json", type=Path, help="also write the profile here")
    parser.add_argument("--child", action="store_true", help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.child:
        print(json.dumps(_child(args.scenarios)))
        return
    profile = compile_profile(tuple(args.scenarios) or None)
    print(profile_table(profile))
    if args.json is not None:
        args.json.write_text(json.dumps(profile, indent=2) + "\n")


if __name__ == "__main__":
    main()
