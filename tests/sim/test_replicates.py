"""Replicated runs: every random effect seeded ``s .. s+N-1``, one after another or on threads."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pandas as pd
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import as_controller
from prr_experiments.experiment import load_config, run_experiment
from prr_experiments.metrics import mean_interval
from prr_experiments.sim import (
    SensorSettings,
    SimSettings,
    execute_replicates,
    prepare_run,
    reference_samples,
    sample_times,
    simulate,
)
from prr_experiments.sim.effects import ActuatorSettings, DisturbanceSettings, PlantEffects

REFERENCES = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))


def test_replicate_r_is_the_single_run_with_seeds_plus_r(robot):
    controller = as_controller(robot, references=REFERENCES)
    sensor = dict(position_noise=1e-6, velocity_noise=1e-4)

    def effects(offset):
        return PlantEffects(
            disturbance=DisturbanceSettings(kind="white_noise", magnitude=20.0, seed=3 + offset),
            actuator=ActuatorSettings(torque_noise=0.01, seed=11 + offset),
        )

    settings = SimSettings(replicates=3, sensor=SensorSettings(seed=5, **sensor))
    results = execute_replicates(
        prepare_run(robot, controller, tr.paper(), settings, effects=effects(0))
    )
    for r, result in enumerate(results):
        single = simulate(
            robot,
            controller,
            tr.paper(),
            SimSettings(sensor=SensorSettings(seed=5 + r, **sensor)),
            effects=effects(r),
        )
        for name in ("pose", "torque", "q_measured", "applied_force", "theta_hat"):
            np.testing.assert_array_equal(
                getattr(result, name), getattr(single, name), err_msg=name
            )
        assert result.metadata["sensor_seed"] == 5 + r
    assert not np.array_equal(results[0].torque, results[1].torque)


def test_replicated_metrics_are_medians_with_intervals_that_bracket_the_mean():
    outcome = run_experiment(
        load_config(
            ["sim.replicates=12", "sim.sensor.position_noise=2e-6", "disturbance=white_noise"]
        )
    )
    metrics, rows = outcome.metrics, pd.DataFrame(outcome.replicate_metrics)
    assert metrics["replicates"] == 12 == len(rows) and metrics["status"] == "completed"
    for key in (
        "x_err_max_mm",
        "position_err_rms_mm",
        "sync_err_rms_mm_s",
        "torque_chatter_rms_Nm",
    ):
        assert metrics[key] == pytest.approx(np.median(rows[key]))
        assert metrics[f"{key}_mean"] == pytest.approx(np.mean(rows[key]))
        assert metrics[f"{key}_ci_low"] < metrics[f"{key}_mean"] < metrics[f"{key}_ci_high"]
    assert list(rows["sensor_seed"]) == list(range(12))


def test_mean_interval_of_constant_values_and_of_one_value():
    assert mean_interval(np.full(5, 2.5)) == (2.5, 2.5)
    low, high = mean_interval(np.array([1.0]))
    assert np.isnan(low) and np.isnan(high)


@pytest.mark.slow
def test_replicates_on_threads_equal_the_serial_loop_bit_for_bit(robot):
    controller = as_controller(robot, references=REFERENCES)
    effects = PlantEffects(
        disturbance=DisturbanceSettings(kind="white_noise", magnitude=20.0, seed=3),
        actuator=ActuatorSettings(torque_noise=0.01, seed=11),
    )
    sensor = SensorSettings(seed=5, position_noise=1e-6, velocity_noise=1e-4)
    runs = {
        threads: execute_replicates(
            prepare_run(
                robot,
                controller,
                tr.paper(),
                SimSettings(replicates=5, threads=threads, sensor=sensor),
                effects=effects,
            )
        )
        for threads in (1, 2)
    }
    for serial, threaded in zip(runs[1], runs[2], strict=True):
        assert threaded.status == serial.status
        for name in ("pose", "torque", "q_measured", "applied_force", "theta_hat"):
            np.testing.assert_array_equal(
                getattr(threaded, name), getattr(serial, name), err_msg=name
            )
    assert not np.array_equal(runs[2][0].torque, runs[2][1].torque)


@pytest.mark.parametrize("threads", [0, 1.5, 257])
def test_threads_outside_their_range_are_refused(threads):
    allowed = r"sim.threads = .* is not allowed: an integer in \[1, 256\]"
    with pytest.raises(ValueError, match=allowed):
        SimSettings(threads=threads)


def test_a_run_on_one_thread_compiles_no_replicate_loop():
    # A child process: this one may have compiled the threaded loop in another test.
    code = (
        "from prr_experiments.experiment import load_config, run_experiment\n"
        "from prr_experiments.sim import loop\n"
        "run_experiment(load_config(['sim.replicates=2', 'sim.duration=0.002']))\n"
        "print(len(loop.run_closed_loop.signatures), len(loop.run_replicates_parallel.signatures))"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.split() == ["1", "0"]
