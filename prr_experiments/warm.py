"""``prr-warm``: compile the numeric core into numba's on-disk cache, so that the jobs of a
sweep load it (under a second) instead of each compiling it (a minute or more).

Run it once per machine, or once per CPU type on a cluster whose nodes share the cache
directory (numba keys cached code on the CPU model). The SLURM launcher submits it as a job
ahead of a sweep's job array (``hydra.launcher.warm_cache``).
"""

from __future__ import annotations

import time

#: The runs that compile what a sweep's job can run: the compiled RK4 loop for every control law
#: (numba compiles a step and a loop per law, :mod:`prr_experiments.control.registry`), and the
#: stepped loop (scipy, MuJoCo) for the default law.
WARM_RUNS = (
    (),
    ("controller=pd",),
    ("controller.variant=lyapunov",),
    ("controller=cross_coupled",),
    ("controller=contouring",),
    ("controller=contouring", "controller.base=pd"),
    ("sim.integrator=scipy",),
)


def warm_core(runs: tuple[tuple[str, ...], ...] = WARM_RUNS) -> float:
    """Run a 1 ms simulation of each of ``runs`` (prr-run overrides), compiling what is not
    cached yet.

    Returns
    -------
    float
        Wall time taken (s): minutes when the cache was empty, a few seconds when it was warm.
    """
    start = time.perf_counter()
    from prr_experiments.experiment import load_config, run_experiment

    for overrides in runs:
        run_experiment(load_config(["sim.duration=0.001", *overrides]))
    return time.perf_counter() - start
