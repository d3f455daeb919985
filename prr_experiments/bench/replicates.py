"""What a study job's replicates cost in the compiled core: one after another against spread
over numba's threads (``sim.threads``)."""

from __future__ import annotations

import dataclasses

from prr_experiments.bench.timing import best_time
from prr_experiments.experiment import build_experiment, load_config
from prr_experiments.sim.simulate import execute_replicates

#: One job of the held-out robustness grid (50 robots of the population, measurement noise,
#: 5 N*m limit).
REPLICATE_JOB = ["experiment=robustness", "condition=circle_step_leg2", "arm=as_paper"]


def bench_replicates(cores: int) -> dict:
    """The replicates of one study job in the compiled core: one after another
    (``run_replicates``) against spread over ``cores`` threads (``run_replicates_parallel``,
    ``sim.threads``), including each replicate's result assembly."""
    setup = build_experiment(load_config(REPLICATE_JOB)).setup
    out = {"replicates_job": " ".join(REPLICATE_JOB), "replicates": len(setup.replicates)}
    for label, threads in (("serial", 1), ("parallel", cores)):
        settings = dataclasses.replace(setup.settings, threads=threads)
        threaded = dataclasses.replace(setup, settings=settings)
        execute_replicates(threaded)
        out[f"replicates_{label}_s"] = best_time(
            lambda job=threaded: execute_replicates(job), repeat=3
        )
    out["replicates_threads"] = cores
    out["replicates_parallel_speedup"] = out["replicates_serial_s"] / out["replicates_parallel_s"]
    return out
