"""``prr-warm``: compile the numeric core into numba's on-disk cache, so that the jobs of a
sweep load it (under a second) instead of each compiling it (a minute or more).

Run it once per machine, or once per CPU type on a cluster whose nodes share the cache
directory (numba keys cached code on the CPU model). The SLURM launcher submits it as a job
ahead of a sweep's job array (``hydra.launcher.warm_cache``).
"""

from __future__ import annotations

import argparse
import os
import time

#: The loops a sweep's job can run: the compiled RK4 loop and the stepped loop (scipy, MuJoCo).
INTEGRATORS = ("rk4", "scipy")


def warm_core(integrators: tuple[str, ...] = INTEGRATORS) -> float:
    """Run a 1 ms simulation through each loop, compiling what is not cached yet.

    Parameters
    ----------
    integrators : tuple of str
        Values of ``sim.integrator`` to run (each compiles its own loop).

    Returns
    -------
    float
        Wall time taken (s): about a minute when the cache was empty, under a few seconds
        when it was warm.
    """
    start = time.perf_counter()
    from prr_experiments.experiment import load_config, run_experiment

    for integrator in integrators:
        run_experiment(load_config(["sim.duration=0.001", f"sim.integrator={integrator}"]))
    return time.perf_counter() - start


def main(argv: list[str] | None = None) -> None:
    """The ``prr-warm`` command."""
    parser = argparse.ArgumentParser(prog="prr-warm", description=__doc__.splitlines()[0])
    parser.parse_args(argv)
    elapsed = warm_core()
    print(f"prr-warm: numeric core ready in {os.environ['NUMBA_CACHE_DIR']} ({elapsed:.1f} s)")


if __name__ == "__main__":
    main()
