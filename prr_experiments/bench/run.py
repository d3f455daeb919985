"""``prr-bench [--json PATH] [--sweep-runs N] [--no-sweep]``.

Times, in one process, the compiled core and the plain-numpy reference of
:mod:`prr_experiments.bench.numpy_twin` on the same work, and prints the ratios:

* one plant derivative ``d/dt (X, X_dot)``;
* one controller step (A-S, composite estimator: FK, regressor, estimator update);
* one paper run (30 ms simulated, 10 kHz control, 10 RK4 substeps), steady state, also with
  every real-world effect on;
* the first paper run of a new process, with compilation (empty numba cache) and with the
  on-disk cache (measured in child processes, since this one has compiled already);
* a sweep of ``--sweep-runs`` paper variants through ``prr-run --multirun`` with the joblib
  launcher on 2 cores, wall time including Hydra (its reference: that many plain-numpy runs,
  extrapolated from the measured one).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

from prr_experiments import trajectories as tr
from prr_experiments._jit import jit
from prr_experiments.bench.numpy_twin import NumpyController, NumpyModel, numpy_closed_loop
from prr_experiments.control import as_controller
from prr_experiments.control.records import ReferenceSample, new_signals
from prr_experiments.control.step import controller_step
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import SensorSettings, SimSettings, simulate
from prr_experiments.sim.effects import (
    ActuatorSettings,
    DisturbanceSettings,
    FrictionSettings,
    PlantEffects,
)
from prr_experiments.sim.plant import STATE_SIZE, new_plant_work, rates_at_into
from prr_experiments.sim.records import PayloadSchedule, References
from prr_experiments.sim.setup import plant_model, reference_samples, sample_times

TARGETS = {
    "plant_derivative_us": 1.0,
    "controller_step_us": 10.0,
    "paper_run_ms": 20.0,
    "sweep_100_s": 60.0,
}


@jit
def _repeat_plant(count, plant, theta, state, start, target, offset, k, work, out):
    for _ in range(count):
        rates_at_into(plant, theta, state, start, target, offset, k, work, out)
    return out[3]


@jit
def _repeat_controller(count, params, state, references, q, q_dot, signals):
    n = references.pose.shape[0]
    for k in range(count):
        j = k % n
        reference = ReferenceSample(references.pose[j], references.rate[j], references.accel[j])
        controller_step(params, state, reference, q[j], q_dot[j], signals)
    return signals.torque[0]


def _best(function, repeat=5):
    """Smallest wall time of ``repeat`` calls (s): the least disturbed measurement."""
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def _paper_setup():
    robot = PRRRobot.default()
    trajectory = tr.paper()
    references = reference_samples(trajectory, sample_times(0.03, 10_000.0))

    def controller():
        return as_controller(robot, references=references)

    return robot, trajectory, references, controller


def bench_plant(robot) -> dict:
    """One right-hand side of the plant the closed loop integrates (the ideal plant: Table 1's
    viscous friction, no disturbance, ideal motors), against the numpy twin's."""
    theta = robot.parameters.with_payload(1.0).theta()
    plant = plant_model(robot, SimSettings(), PayloadSchedule(theta, theta, 0))
    state = np.array([0.01, 0.005, 0.6, 1.0, 0.5, 40.0])
    force = np.array([3000.0, -2000.0, 1000.0])
    padded = np.zeros(STATE_SIZE)
    padded[:6] = state
    args = (plant, theta, padded, force, force, 0.0, 0, new_plant_work(), np.empty(STATE_SIZE))
    _repeat_plant(10, *args)
    count = 200_000
    compiled = _best(lambda: _repeat_plant(count, *args)) / count
    python_call = _best(lambda: [rates_at_into(*args) for _ in range(20_000)]) / 20_000
    model = NumpyModel(robot)
    reference = (
        _best(lambda: [model.plant_derivative(theta, state, force) for _ in range(2_000)]) / 2_000
    )
    return {
        "plant_derivative_us": compiled * 1e6,
        "plant_derivative_python_call_us": python_call * 1e6,
        "plant_derivative_numpy_us": reference * 1e6,
    }


def bench_controller(robot, trajectory, controller_factory) -> dict:
    result = simulate(robot, controller_factory(), trajectory)
    references = np.hstack(
        [result.pose_desired, result.pose_rate_desired, trajectory.evaluate(result.time)[2]]
    )
    q = np.ascontiguousarray(result.q_measured)
    q_dot = np.ascontiguousarray(result.q_dot_measured)
    controller = controller_factory()
    records = References(
        np.ascontiguousarray(references[:, :3]),
        np.ascontiguousarray(references[:, 3:6]),
        np.ascontiguousarray(references[:, 6:]),
    )
    signals = new_signals()
    _repeat_controller(
        10,
        controller.params,
        controller.initial_state(references[0, :3]),
        records,
        q,
        q_dot,
        signals,
    )

    def compiled_run():
        state = controller.initial_state(references[0, :3])
        _repeat_controller(
            references.shape[0], controller.params, state, records, q, q_dot, signals
        )

    compiled = _best(compiled_run) / references.shape[0]

    def numpy_run():
        replay = NumpyController(robot, controller.params, references[0, :3])
        for k in range(references.shape[0]):
            replay.step(references[k], q[k], q_dot[k])

    reference = _best(numpy_run, repeat=3) / references.shape[0]
    return {"controller_step_us": compiled * 1e6, "controller_step_numpy_us": reference * 1e6}


def bench_paper_run(robot, trajectory, references, controller_factory) -> dict:
    simulate(robot, controller_factory(), trajectory)
    steady = _best(lambda: simulate(robot, controller_factory(), trajectory), repeat=10)
    controller = controller_factory()
    theta = robot.theta
    reference = _best(
        lambda: numpy_closed_loop(robot, controller.params, theta, references, 10), repeat=2
    )
    # Every real-world effect on at once (SPEC 13): its cost per control period.
    effects = PlantEffects(
        friction=FrictionSettings(law="lugre"),
        disturbance=DisturbanceSettings(kind="white_noise", magnitude=20.0),
        actuator=ActuatorSettings(
            time_constant=5e-4, delay_samples=1, torque_constant_error=(0.02, -0.02, 0.0),
            torque_noise=0.01,
        ),
    )  # fmt: skip
    noisy = SimSettings(
        sensor=SensorSettings(
            position_noise=1e-6, encoder_counts=4096, velocity="filtered_difference"
        )
    )
    simulate(robot, controller_factory(), trajectory, noisy, effects=effects)
    with_effects = _best(
        lambda: simulate(robot, controller_factory(), trajectory, noisy, effects=effects), repeat=10
    )
    out = {
        "paper_run_ms": steady * 1e3,
        "paper_run_numpy_ms": reference * 1e3,
        "paper_run_simulated_ms": 30.0,
        "control_periods": references.shape[0],
        "period_model_us": steady / references.shape[0] * 1e6,
        "period_model_effects_us": with_effects / references.shape[0] * 1e6,
    }
    try:
        import mujoco  # noqa: F401
    except ImportError:
        return out
    mujoco_settings = SimSettings(plant="mujoco")
    simulate(robot, controller_factory(), trajectory, mujoco_settings)
    mujoco_run = _best(
        lambda: simulate(robot, controller_factory(), trajectory, mujoco_settings), repeat=5
    )
    out["paper_run_mujoco_ms"] = mujoco_run * 1e3
    out["period_mujoco_us"] = mujoco_run / references.shape[0] * 1e6
    return out


FIRST_RUN = (
    "import time; t0 = time.perf_counter(); "
    "from prr_experiments.experiment import load_config, run_experiment; "
    "t1 = time.perf_counter(); run_experiment(load_config(['output.figures=false'])); "
    "t2 = time.perf_counter(); print(t1 - t0, t2 - t1)"
)


def bench_first_run() -> dict:
    """First paper run in a new process: empty numba cache, then the on-disk cache."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        for label in ("compile", "cached"):
            environment = dict(os.environ, NUMBA_CACHE_DIR=cache)
            process = subprocess.run(
                [sys.executable, "-c", FIRST_RUN],
                capture_output=True,
                text=True,
                env=environment,
                check=True,
            )
            imports, first = (float(value) for value in process.stdout.split()[-2:])
            out[f"first_run_{label}_s"] = first
            out[f"first_run_{label}_import_s"] = imports
    return out


def bench_sweep(runs: int, paper_numpy_ms: float) -> dict:
    """``runs`` paper variants via ``prr-run --multirun`` with joblib on 2 cores."""
    payloads = max(1, runs // 10)
    rates = runs // payloads
    masses = ",".join(f"{0.1 * k:g}" for k in range(payloads))
    control_rates = ",".join(str(10_000 + 100 * k) for k in range(rates))
    executable = Path(sys.executable).parent / "prr-run"
    with tempfile.TemporaryDirectory() as folder:
        command = [
            str(executable),
            "--multirun",
            "hydra/launcher=joblib",
            "hydra.launcher.n_jobs=2",
            f"payload.mass={masses}",
            f"sim.control_rate={control_rates}",
            "output.figures=false",
            f"hydra.sweep.dir={folder}/sweep",
        ]
        start = time.perf_counter()
        subprocess.run(command, capture_output=True, text=True, check=True, cwd=folder)
        wall = time.perf_counter() - start
        done = len(list(Path(folder, "sweep").glob("*/metrics.json")))
    return {
        "sweep_runs": done,
        "sweep_wall_s": wall,
        "sweep_per_run_s": wall / max(done, 1),
        "sweep_numpy_estimate_s": done * paper_numpy_ms / 1e3 / 2,
    }


def report(numbers: dict) -> str:
    rows = [
        (
            "plant derivative (us)",
            "plant_derivative_us",
            "plant_derivative_numpy_us",
            TARGETS["plant_derivative_us"],
        ),
        (
            "controller step (us)",
            "controller_step_us",
            "controller_step_numpy_us",
            TARGETS["controller_step_us"],
        ),
        ("paper run, steady (ms)", "paper_run_ms", "paper_run_numpy_ms", TARGETS["paper_run_ms"]),
    ]
    lines = [f"{'':34s}{'compiled':>12s}{'numpy':>12s}{'ratio':>10s}{'target':>10s}"]
    for label, ours, reference, target in rows:
        ratio = numbers[reference] / numbers[ours]
        lines.append(
            f"{label:34s}{numbers[ours]:12.3f}{numbers[reference]:12.1f}{ratio:9.0f}x{target:10g}"
        )
    python_call = numbers["plant_derivative_python_call_us"]
    lines.append(f"{'  one plant call from Python (us)':34s}{python_call:12.3f}")
    lines.append(f"{'  paper run / real time':34s}{numbers['paper_run_ms'] / 30.0:12.3f}")
    lines.append(
        f"{'  per control period, our plant (us)':34s}{numbers['period_model_us']:12.1f}"
        "   (controller + 10 RK4 substeps)"
    )
    if "period_model_effects_us" in numbers:
        lines.append(
            f"{'  ... with every effect on (us)':34s}{numbers['period_model_effects_us']:12.1f}"
            "   (LuGre, noise disturbance, lag, delay, gain errors, torque and sensor noise)"
        )
    if "period_mujoco_us" in numbers:
        lines.append(
            f"{'  per control period, MuJoCo (us)':34s}{numbers['period_mujoco_us']:12.1f}"
            "   (controller + one MuJoCo RK4 step, Python loop)"
        )
    for label in ("compile", "cached"):
        key = f"first_run_{label}_s"
        if key in numbers:
            lines.append(
                f"{'first paper run, ' + label + ' (s)':34s}{numbers[key]:12.2f}"
                f"{'':22s}  (imports {numbers[key.replace('_s', '_import_s')]:.2f} s)"
            )
    if "sweep_wall_s" in numbers:
        runs = numbers["sweep_runs"]
        ratio = numbers["sweep_numpy_estimate_s"] / numbers["sweep_wall_s"]
        lines.append(
            f"{f'{runs}-run sweep, joblib x2 (s)':34s}{numbers['sweep_wall_s']:12.1f}"
            f"{numbers['sweep_numpy_estimate_s']:12.1f}{ratio:9.0f}x{TARGETS['sweep_100_s']:10g}"
        )
        lines.append(
            "  (numpy column of the sweep: runs x one numpy paper run / 2 cores, estimated)"
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--json", type=Path, default=Path("outputs/bench.json"))
    parser.add_argument("--sweep-runs", type=int, default=100)
    parser.add_argument("--no-sweep", action="store_true")
    parser.add_argument("--no-first-run", action="store_true")
    args = parser.parse_args(argv)
    robot, trajectory, references, controller_factory = _paper_setup()
    numbers = {
        "machine": {
            "python": platform.python_version(),
            "numba": numba.__version__,
            "numpy": np.__version__,
            "cpu_count": os.cpu_count(),
            "processor": platform.processor() or platform.machine(),
        }
    }
    numbers.update(bench_plant(robot))
    numbers.update(bench_controller(robot, trajectory, controller_factory))
    numbers.update(bench_paper_run(robot, trajectory, references, controller_factory))
    if not args.no_first_run:
        numbers.update(bench_first_run())
    if not args.no_sweep:
        numbers.update(bench_sweep(args.sweep_runs, numbers["paper_run_numpy_ms"]))
    print(report(numbers))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(numbers, indent=2) + "\n")
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
