"""``prr-bench [--json PATH] [--sweep-runs N] [--no-sweep] [--no-first-run] [--sweeper
prr|basic] [--study [--study-dir DIR]]``.

Times, in one process, the compiled core and the plain-numpy reference of
:mod:`prr_experiments.bench.numpy_twin` on the same work, prints the ratios and checks each
figure against issues 14 and 23's targets (:data:`prr_experiments.bench.report.TARGETS`):

* one plant right-hand side ``d/dt (X, X_dot, z)`` (what the loop integrates);
* one controller step (A-S, composite estimator: FK, regressor, estimator update);
* one whole control period of the compiled loop (controller, FK, plant integration, checks,
  log), effects off and with every real-world effect on, and MuJoCo's ``mj_step`` alone on
  the project's MJCF of the same robot;
* one paper run (30 ms simulated, 10 kHz control, RK4 steps of at most ``sim.max_step``),
  steady state, including the per-run Python setup;
* the first paper run of a new process, with compilation (empty numba cache) and with the
  on-disk cache (measured in child processes, since this one has compiled already);
* Hydra's composition of one job's config, and what a job of a serial value sweep costs
  beyond its simulation (:mod:`prr_experiments.bench.sweeps`);
* ``prr-tune`` trials of A-S on the training conditions: the share of a trial that is not
  simulation;
* a sweep of ``--sweep-runs`` paper variants, and a 1,000-job value sweep with its report,
  through ``prr-run --multirun`` with the joblib launcher on 2 cores, wall time;
* with ``--study``: the held-out robustness grid through joblib, its wall time, efficiency
  and time before its first job.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path

import numba
import numpy as np

from prr_experiments import options
from prr_experiments import trajectories as tr
from prr_experiments._jit import jit
from prr_experiments.allowed import Integer
from prr_experiments.bench.numpy_twin import NumpyController, NumpyModel, numpy_closed_loop
from prr_experiments.bench.replicates import bench_replicates
from prr_experiments.bench.report import report
from prr_experiments.bench.sweeps import (
    STUDY,
    SWEEPERS,
    bench_compose,
    bench_first_run,
    bench_job_overhead,
    bench_study,
    bench_sweep,
    bench_sweep_1000,
    bench_tune,
)
from prr_experiments.bench.timing import best_time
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
from prr_experiments.sim.loop import run_closed_loop
from prr_experiments.sim.plant_dynamics import (
    STATE_SIZE,
    new_plant_work,
    rates_at_into,
    rk4_period_into,
)
from prr_experiments.sim.records import PayloadSchedule, References, new_run_log
from prr_experiments.sim.run_records import plant_model
from prr_experiments.sim.setup import prepare_run, reference_samples, sample_times


@jit
def _repeat_plant(count, plant, theta, state, start, target, offset, k, work, out):
    for _ in range(count):
        rates_at_into(plant, theta, state, start, target, offset, k, work, out)
    return out[3]


@jit
def _repeat_rk4_period(count, plant, theta, initial, start, target, period, work, state):
    for _ in range(count):
        for j in range(STATE_SIZE):
            state[j] = initial[j]
        rk4_period_into(plant, theta, 0, start, target, state, period, 1, work)
    return state[3]


@jit
def _repeat_controller(count, params, state, references, q, q_dot, signals):
    n = references.pose.shape[0]
    for k in range(count):
        j = k % n
        reference = ReferenceSample(references.pose[j], references.rate[j], references.accel[j])
        controller_step(params, state, reference, q[j], q_dot[j], signals)
    return signals.torque[0]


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
    compiled = best_time(lambda: _repeat_plant(count, *args)) / count
    python_call = best_time(lambda: [rates_at_into(*args) for _ in range(20_000)]) / 20_000
    # What the integrator pays per evaluation: one RK4 period (one step, four evaluations and
    # the stage updates) over four, from the same state each time.
    rk4_args = (plant, theta, padded, force, force, 1e-4, new_plant_work(), np.empty(STATE_SIZE))
    _repeat_rk4_period(10, *rk4_args)
    periods = 50_000
    in_rk4 = best_time(lambda: _repeat_rk4_period(periods, *rk4_args)) / periods / 4
    model = NumpyModel(robot)
    reference = (
        best_time(lambda: [model.plant_derivative(theta, state, force) for _ in range(2_000)])
        / 2_000
    )
    return {
        "plant_derivative_us": compiled * 1e6,
        "plant_derivative_in_rk4_us": in_rk4 * 1e6,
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

    compiled = best_time(compiled_run) / references.shape[0]

    def numpy_run():
        replay = NumpyController(robot, controller.params, references[0, :3])
        for k in range(references.shape[0]):
            replay.step(references[k], q[k], q_dot[k])

    reference = best_time(numpy_run, repeat=3) / references.shape[0]
    return {"controller_step_us": compiled * 1e6, "controller_step_numpy_us": reference * 1e6}


def _every_effect():
    """Every real-world effect on at once (SPEC 13), with realistic sensing."""
    effects = PlantEffects(
        friction=FrictionSettings(law="lugre"),
        disturbance=DisturbanceSettings(kind="white_noise", magnitude=20.0),
        actuator=ActuatorSettings(
            time_constant=5e-4, delay_samples=1, torque_constant_error=(0.02, -0.02, 0.0),
            torque_noise=0.01,
        ),
    )  # fmt: skip
    settings = SimSettings(
        sensor=SensorSettings(
            position_noise=1e-6, encoder_counts=4096, velocity="filtered_difference"
        )
    )
    return settings, effects


def _loop_only(setup) -> float:
    """Wall time (s) of the compiled closed loop alone on a prepared run (fresh state and log
    each time; no Python setup or result assembly)."""
    replicate = setup.replicates[0]

    def run():
        state = replicate.controller.initial_state(setup.references.pose[0])
        log = new_run_log(setup.times.size, replicate.params.theta_nominal.size)
        start = time.perf_counter()
        run_closed_loop(
            replicate.plant, replicate.sensor, replicate.params, state, setup.references,
            setup.initial_state, setup.substeps, log,
        )  # fmt: skip
        return time.perf_counter() - start

    run()
    return min(run() for _ in range(20))


def bench_control_period(robot, trajectory, controller_factory) -> dict:
    """One whole control period of the compiled loop (A-S + composite estimator + FK + plant
    integration + checks + log, 10 kHz), effects off and every effect on."""
    ideal = prepare_run(robot, controller_factory(), trajectory, SimSettings())
    settings, effects = _every_effect()
    real = prepare_run(robot, controller_factory(), trajectory, settings, effects=effects)
    return {
        "control_period_us": _loop_only(ideal) / ideal.times.size * 1e6,
        "control_period_substeps": ideal.substeps,
        "control_period_effects_us": _loop_only(real) / real.times.size * 1e6,
        "control_period_effects_substeps": real.substeps,
    }


def bench_mujoco_step(robot, trajectory, controller_factory) -> dict:
    """MuJoCo's ``mj_step`` alone (RK4, one step per 10 kHz period) on the project's MJCF of
    the same robot, from the paper move's first state with held slider forces."""
    try:
        import mujoco

        from prr_experiments.sim.mujoco.plant import MujocoPlant
    except ImportError:
        return {}
    setup = prepare_run(robot, controller_factory(), trajectory, SimSettings())
    plant = MujocoPlant(robot, setup.plant, setup.initial_state, setup.settings.control_period)
    model, data = plant.model, plant.data
    initial = (data.qpos.copy(), data.qvel.copy())
    steps = 2_000

    def run():
        data.qpos[:], data.qvel[:] = initial
        data.qfrc_applied[:] = 0.0
        data.qfrc_applied[plant.slider_dof] = (50.0, -30.0, 20.0)
        step = mujoco.mj_step
        start = time.perf_counter()
        for _ in range(steps):
            step(model, data)
        return time.perf_counter() - start

    run()
    return {"mujoco_step_us": min(run() for _ in range(5)) / steps * 1e6}


def bench_paper_run(robot, trajectory, references, controller_factory) -> dict:
    simulate(robot, controller_factory(), trajectory)
    steady = best_time(lambda: simulate(robot, controller_factory(), trajectory), repeat=10)
    controller = controller_factory()
    theta = robot.theta
    reference = best_time(
        lambda: numpy_closed_loop(robot, controller.params, theta, references, 1), repeat=2
    )
    noisy, effects = _every_effect()
    simulate(robot, controller_factory(), trajectory, noisy, effects=effects)
    with_effects = best_time(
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
    mujoco_run = best_time(
        lambda: simulate(robot, controller_factory(), trajectory, mujoco_settings), repeat=5
    )
    out["paper_run_mujoco_ms"] = mujoco_run * 1e3
    out["period_mujoco_us"] = mujoco_run / references.shape[0] * 1e6
    return out


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(
        prog="prr-bench", description=" ".join(__doc__.split("\n\n")[1].split())
    )
    parser.add_argument("--json", type=options.output_file, default=Path("outputs/bench.json"))
    parser.add_argument("--sweep-runs", type=options.integer(Integer(1, 100_000)), default=100)
    parser.add_argument("--no-sweep", action="store_true")
    parser.add_argument("--no-first-run", action="store_true")
    parser.add_argument(
        "--study",
        action="store_true",
        help="also time the study grid (the held-out robustness grid) through joblib",
    )
    parser.add_argument(
        "--study-launcher",
        choices=("joblib", "threads"),
        default="joblib",
        help="with --study: joblib, one job per core (sim.threads=1), or threads, Hydra's "
        "basic launcher running one job at a time with its replicates on every core",
    )
    parser.add_argument(
        "--sweeper",
        choices=SWEEPERS,
        default="prr",
        help="the sweeper of every sweep timed: prr-run's (prr), or Hydra's basic sweeper with "
        "Hydra's own launchers and run_job (basic: the before of issue 23)",
    )
    parser.add_argument(
        "--study-dir",
        type=options.folder,
        help="with --study: keep the study's sweep here (default: a temporary directory)",
    )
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
    numbers.update(bench_control_period(robot, trajectory, controller_factory))
    numbers.update(bench_mujoco_step(robot, trajectory, controller_factory))
    numbers.update(bench_replicates(os.cpu_count() or 1))
    numbers.update(bench_paper_run(robot, trajectory, references, controller_factory))
    numbers.update(bench_compose())
    if not args.no_first_run:
        numbers.update(bench_first_run())
    numbers.update(bench_tune())
    if not args.no_sweep:
        numbers["sweeper"] = args.sweeper
        numbers.update(bench_job_overhead(numbers["hydra_compose_ms"], sweeper=args.sweeper))
        numbers.update(bench_sweep(args.sweep_runs, numbers["paper_run_numpy_ms"], args.sweeper))
        numbers.update(bench_sweep_1000(sweeper=args.sweeper))
    if args.study:
        numbers["sweeper"] = args.sweeper
        numbers.update(
            bench_study(
                numbers["control_period_effects_us"],
                STUDY,
                args.study_dir,
                args.study_launcher,
                args.sweeper,
            )
        )
    print(report(numbers))
    args.json.parent.mkdir(parents=True, exist_ok=True)
    args.json.write_text(json.dumps(numbers, indent=2) + "\n")
    print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
