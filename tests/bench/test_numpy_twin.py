"""The plain-numpy reference of the benchmark computes what the compiled core computes."""

import numpy as np
from hypothesis import given, settings

from prr_experiments import trajectories as tr
from prr_experiments.bench.numpy_twin import NumpyController, NumpyModel, numpy_closed_loop
from prr_experiments.control import EstimatorSettings, as_controller, pd_controller
from prr_experiments.robot.dynamics import new_state_terms, plant_derivative_into
from prr_experiments.sim import (
    PayloadSettings,
    SensorSettings,
    SimSettings,
    reference_samples,
    sample_times,
    simulate,
)
from prr_experiments.sim.plant_dynamics import STATE_SIZE, new_plant_work, rates_at_into
from prr_experiments.sim.records import PayloadSchedule
from prr_experiments.sim.run_records import plant_model
from tests.conftest import pose_rates, workspace_poses

REFERENCES = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))


@settings(max_examples=30, deadline=None)
@given(pose=workspace_poses(), pose_rate=pose_rates())
def test_plant_derivative_agrees(robot, pose, pose_rate):
    theta = robot.parameters.with_payload(0.7, 1e-3).theta()
    state = np.concatenate([pose, pose_rate])
    force = np.array([300.0, -1200.0, 800.0])
    compiled = np.empty(6)
    plant_derivative_into(
        robot.geometry_record,
        theta,
        state,
        force,
        new_state_terms(),
        np.empty((4, 3, 3)),
        compiled,
    )
    reference = NumpyModel(robot).plant_derivative(theta, state, force)
    np.testing.assert_allclose(reference, compiled, rtol=1e-10, atol=1e-9)
    # ... and what the closed loop integrates (the ideal plant), which prr-bench times.
    plant = plant_model(robot, SimSettings(), PayloadSchedule(theta, theta, 0))
    padded, rates = np.zeros(STATE_SIZE), np.empty(STATE_SIZE)
    padded[:6] = state
    status = rates_at_into(plant, theta, padded, force, force, 0.0, 0, new_plant_work(), rates)
    assert status == 0 and np.all(rates[6:] == 0.0)
    np.testing.assert_allclose(reference, rates[:6], rtol=1e-10, atol=1e-9)


def _replay(robot, controller, result):
    replay = NumpyController(robot, controller.params, result.pose_desired[0])
    references = np.hstack(
        [result.pose_desired, result.pose_rate_desired, tr.paper().evaluate(result.time)[2]]
    )
    return np.array(
        [
            replay.step(reference, q, q_dot)
            for reference, q, q_dot in zip(
                references, result.q_measured, result.q_dot_measured, strict=True
            )
        ]
    )


def test_controller_steps_agree_on_a_recorded_stream(robot):
    sensor = SensorSettings(position_noise=1e-6, velocity_noise=1e-4, seed=5)
    for controller in (
        as_controller(robot, references=REFERENCES),
        as_controller(robot, references=REFERENCES, estimator=EstimatorSettings(mode="gradient")),
        pd_controller(robot),
    ):
        result = simulate(
            robot, controller, tr.paper(), SimSettings(sensor=sensor), PayloadSettings(mass=1.0)
        )
        torques = _replay(robot, controller, result)
        np.testing.assert_allclose(torques, result.torque, rtol=1e-8, atol=1e-9)


def test_closed_loop_agrees(robot):
    controller = as_controller(robot, references=REFERENCES)
    theta = robot.parameters.with_payload(0.5).theta()
    result = simulate(robot, controller, tr.paper(), payload=PayloadSettings(mass=0.5))
    assert result.metadata["substeps"] == 1  # the ideal plant at 10 kHz (sim/stepping.py)
    torques = numpy_closed_loop(robot, controller.params, theta, REFERENCES, substeps=1)
    np.testing.assert_allclose(torques, result.torque, rtol=1e-7, atol=1e-8)
