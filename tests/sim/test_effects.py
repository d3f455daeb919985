"""Real-world effects of the true plant (SPEC 13): friction, disturbances, actuators, sensors.

Each test checks a physical property with a known answer, not that the code runs.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from prr_experiments import trajectories as tr
from prr_experiments.control import pd_controller
from prr_experiments.sim import PayloadSettings, SensorSettings, SimSettings, simulate
from prr_experiments.sim.effects import (
    ActuatorSettings,
    DisturbanceSettings,
    FrictionSettings,
    PlantEffects,
    friction_model,
)
from prr_experiments.sim.plant_dynamics import friction_into
from prr_experiments.sim.run_records import payload_schedule, plant_model
from prr_experiments.sim.stepped_plants import ModelPlant

PERIOD = 1e-4
FRICTIONS = {
    "none": FrictionSettings(),
    "coulomb": FrictionSettings(law="coulomb", viscous=(2.0, 3.0, 4.0)),
    "stribeck": FrictionSettings(law="stribeck", viscous=(2.0, 3.0, 4.0)),
    "lugre": FrictionSettings(law="lugre", viscous=(0.4, 0.4, 0.4)),
}
HOLD = tr.PointToPoint(start=tr.PAPER_START, end=tr.PAPER_START, move_time=0.01)


def _plant(robot, effects, n, payload=None):
    settings = SimSettings()
    schedule = payload_schedule(robot, payload or PayloadSettings(), PERIOD)
    return plant_model(robot, settings, schedule, effects, np.arange(n) * PERIOD)


def _friction(settings, velocity, bristle=(0.0, 0.0, 0.0), robot_viscous=1.3e-4):
    model = friction_model(settings, robot_viscous)
    force, rate = np.empty(3), np.empty(3)
    friction_into(model, np.asarray(velocity, float), np.asarray(bristle, float), force, rate)
    return force, rate


@pytest.mark.parametrize("law", list(FRICTIONS))
def test_friction_only_dissipates_in_free_motion(robot, law):
    """From a moving state with the motors off, the mechanical energy (kinetic, plus the
    bristles' potential 0.5 sigma_0 z^2 for LuGre) never increases, and what it loses is the
    work of friction, ``integral (F_f . v - sigma_0 z . z_dot) dt``."""
    effects = PlantEffects(friction=FRICTIONS[law])
    steps = 400
    model = _plant(robot, effects, steps)
    plant = ModelPlant(model, np.r_[0.0, 0.0, 0.3, 0.1, -0.05, 2.0], PERIOD, 10)
    stiffness = np.asarray(FRICTIONS[law].bristle_stiffness) if law == "lugre" else np.zeros(3)
    energies, powers = [], []
    for k in range(steps):
        pose, rate, bristle = plant.state[:3], plant.state[3:6], plant.state[6:9].copy()
        velocity = robot.jacobian(pose) @ rate
        force, bristle_rate = np.empty(3), np.empty(3)
        friction_into(model.friction, velocity, bristle, force, bristle_rate)
        energies.append(robot.kinetic_energy(pose, rate) + 0.5 * np.sum(stiffness * bristle**2))
        powers.append(force @ velocity - np.sum(stiffness * bristle * bristle_rate))
        assert plant.advance(k, np.zeros(3), np.zeros(3))
    energies, powers = np.array(energies), np.array(powers)
    assert np.all(np.diff(energies) <= 1e-12 * energies[0]), np.max(np.diff(energies))
    assert np.all(powers >= -1e-9 * energies[0] / PERIOD)
    work = np.sum(0.5 * (powers[1:] + powers[:-1])) * PERIOD
    lost = energies[0] - energies[-1]
    assert lost > 0 and lost == pytest.approx(work, rel=1e-3)
    if law != "none":
        assert lost > 0.1 * energies[0]  # newtons of dry friction, not Table 1's 1e-4 kg/s


def test_lugre_at_constant_velocity_settles_on_the_stribeck_curve():
    """At constant v the bristle law is linear in z, z_dot = v - (sigma_0 |v| / g(v)) z, so every
    z settles with time constant g / (sigma_0 |v|) at z = g(v) sgn(v) / sigma_0, where
    F = g(v) sgn(v) + sigma_2 v: the Stribeck curve (known answer)."""
    settings = FRICTIONS["lugre"]
    coulomb, static = np.asarray(settings.coulomb), np.asarray(settings.static)
    sigma_0 = np.asarray(settings.bristle_stiffness)
    for v in (-0.05, -0.003, 0.0007, 0.004, 0.2):
        velocity = np.full(3, v)
        curve = coulomb + (static - coulomb) * np.exp(
            -((v / np.asarray(settings.stribeck_velocity)) ** 2)
        )
        steady = curve * np.sign(v) / sigma_0
        force, rate = _friction(settings, velocity, steady)
        np.testing.assert_allclose(rate, 0.0, atol=1e-12 * abs(v))
        np.testing.assert_allclose(
            force, curve * np.sign(v) + np.asarray(settings.viscous) * v, rtol=1e-12
        )
        # The rate's slope in z is -sigma_0 |v| / g: the decay toward that point.
        _, off = _friction(settings, velocity, steady + 1e-6)
        np.testing.assert_allclose(off / 1e-6, -sigma_0 * abs(v) / curve, rtol=1e-6)
    # Integrated, from rest, at 4 mm/s for 30 time constants: on the curve.
    velocity = np.full(3, 0.004)
    bristle = np.zeros(3)
    tau = np.max(curve_at(settings, 0.004) / (sigma_0 * 0.004))
    dt = tau / 200
    for _ in range(6000):
        _, rate = _friction(settings, velocity, bristle)
        bristle = bristle + dt * rate
    force, _ = _friction(settings, velocity, bristle)
    np.testing.assert_allclose(
        force, curve_at(settings, 0.004) + np.asarray(settings.viscous) * 0.004, rtol=1e-9
    )


def curve_at(settings, v):
    coulomb, static = np.asarray(settings.coulomb), np.asarray(settings.static)
    return coulomb + (static - coulomb) * np.exp(
        -((v / np.asarray(settings.stribeck_velocity)) ** 2)
    )


def test_smooth_coulomb_tends_to_the_signum():
    settings = FrictionSettings(law="coulomb", viscous=(0.0, 0.0, 0.0))
    for v in (1e-2, 0.1, 1.0):  # 10 to 1000 times the smoothing velocity v_c = 1 mm/s
        force, _ = _friction(settings, [v, -v, v])
        np.testing.assert_allclose(
            force,
            np.asarray(settings.coulomb) * [1, -1, 1],
            rtol=2 * math.exp(-2 * v / 1e-3) + 1e-15,
        )
    force, _ = _friction(settings, [1e-3, 0.0, -1e-3])  # v = v_c: tanh(1) of F_c; v = 0: none
    np.testing.assert_allclose(
        force, np.asarray(settings.coulomb) * [math.tanh(1), 0, -math.tanh(1)]
    )


def test_stribeck_peaks_at_the_breakaway_force_near_the_breakaway_velocity():
    """Simscape's curve: its maximum is close to F_s, reached near v_brk (viscous off)."""
    settings = FrictionSettings(law="stribeck", viscous=(0.0, 0.0, 0.0))
    velocities = np.linspace(1e-5, 0.05, 20001)
    forces = np.array([_friction(settings, [v, v, v])[0] for v in velocities])
    peak = forces.max(axis=0)
    np.testing.assert_allclose(peak, settings.static, rtol=0.05)
    at = velocities[forces.argmax(axis=0)]
    assert np.all((at > 0.2 * 0.005) & (at < 2 * 0.005))
    np.testing.assert_allclose(forces[-1], settings.coulomb, rtol=1e-3)  # Coulomb far out


EVERYTHING = PlantEffects(
    friction=FRICTIONS["lugre"],
    disturbance=DisturbanceSettings(
        kind="white_noise", magnitude=30.0, start_time=0.0, legs=(1.0, 0.5, 0.0)
    ),
    actuator=ActuatorSettings(time_constant=3e-4, torque_constant_error=(0.02, -0.03, 0.0)),
)


@pytest.mark.parametrize(
    "effects",
    [
        EVERYTHING,
        PlantEffects(
            friction=FRICTIONS["stribeck"],
            disturbance=DisturbanceSettings(
                kind="step", magnitude=40.0, target="platform", legs=(1.0, -1.0, 0.1)
            ),
        ),
    ],
    ids=["lugre+noise+lag", "stribeck+platform step"],
)
def test_rk4_plant_agrees_with_dop853_with_every_effect_on(robot, effects):
    """The compiled plant at the default step (RK4, steps derived from sim.max_step) against the
    adaptive DOP853 reference, same held forces: pose within 1e-8 m over the paper's move."""
    settings = SimSettings(settle_time=0.005)
    reference = simulate(
        robot,
        pd_controller(robot),
        tr.paper(),
        SimSettings(integrator="scipy", settle_time=0.005),
        effects=effects,
    )
    fixed = simulate(robot, pd_controller(robot), tr.paper(), settings, effects=effects)
    assert fixed.ok and reference.ok
    assert np.max(np.abs(fixed.pose[:, :2] - reference.pose[:, :2])) < 1e-8
    assert (
        np.max(np.abs(fixed.pose[:, 2] - reference.pose[:, 2]))
        < 1e-8 / robot.geometry.platform_radius
    )


def _at_rest_under_pd(robot, disturbance, duration=0.6):
    controller = pd_controller(robot, K_p=2e5, K_d=4e3, feedforward=True)
    settings = SimSettings(duration=duration)
    return controller, simulate(
        robot, controller, HOLD, settings, effects=PlantEffects(disturbance=disturbance)
    )


def test_step_on_one_leg_deflects_that_leg_by_force_over_stiffness(robot):
    force = 5.0  # small: the platform's deflection is then linear in it to 1e-4
    controller, result = _at_rest_under_pd(
        robot,
        DisturbanceSettings(kind="step", magnitude=force, start_time=0.05, legs=(1.0, 0.0, 0.0)),
    )
    assert result.ok
    error = result.tracking_error[-1]
    np.testing.assert_allclose(error[0], force / 2e5, rtol=1e-6)
    np.testing.assert_allclose(error[1:], 0.0, atol=1e-6 * force / 2e5)
    # The platform moves by J_P^-1 of the sliders' deflection (statics of the loop closure).
    deflection = result.pose[-1] - result.pose_desired[-1]
    expected = np.linalg.solve(robot.jacobian(result.pose_desired[-1]), error)
    np.testing.assert_allclose(deflection, expected, rtol=1e-4, atol=1e-12)
    # Statics: no net force on any slider, so motor 1 holds the disturbance and the others 0.
    np.testing.assert_allclose(result.force[-1], [-force, 0.0, 0.0], atol=1e-6 * force)


def test_platform_wrench_is_balanced_by_the_transposed_jacobian(robot):
    """A wrench w on the platform at rest: the sliders push back F = -J_P^-T w, so under PD the
    joint error is e = J_P^-T w / K_p."""
    wrench = np.array([30.0, -20.0, 1.5])
    scale = 30.0
    _, result = _at_rest_under_pd(
        robot,
        DisturbanceSettings(
            kind="step",
            magnitude=scale,
            start_time=0.05,
            target="platform",
            legs=tuple(wrench / scale),
        ),
    )
    assert result.ok
    jac = robot.jacobian(result.pose[-1])
    expected = np.linalg.solve(jac.T, wrench) / 2e5
    np.testing.assert_allclose(result.tracking_error[-1], expected, rtol=1e-4)
    np.testing.assert_allclose(result.force[-1], -np.linalg.solve(jac.T, wrench), rtol=1e-4)


def test_impulse_periodic_and_noise_act_when_and_where_they_should(robot):
    times = np.arange(2000) * PERIOD
    from prr_experiments.sim.effects import disturbance_signals

    impulse = disturbance_signals(
        DisturbanceSettings(
            kind="impulse", magnitude=5.0, start_time=0.01, duration=0.002, legs=(0.0, 1.0, 0.0)
        ),
        times,
        PERIOD,
    )
    on = np.flatnonzero(impulse.slider_force[:, 1])
    assert on[0] == 100 and on[-1] == 119 and np.all(impulse.slider_force[:, [0, 2]] == 0)
    periodic = disturbance_signals(
        DisturbanceSettings(
            kind="periodic", magnitude=2.0, start_time=0.0, frequency=50.0, legs=(1.0, 1.0, 1.0)
        ),
        times,
        PERIOD,
    )
    np.testing.assert_allclose(periodic.slider_force[50, 0], 2.0)  # a quarter of 20 ms
    noise = disturbance_signals(
        DisturbanceSettings(
            kind="white_noise", magnitude=3.0, start_time=0.0, bandwidth=2000.0, seed=4
        ),
        np.arange(200_000) * PERIOD,
        PERIOD,
    )
    assert np.std(noise.slider_force[:, 0]) == pytest.approx(3.0, rel=0.02)
    lag_one = np.corrcoef(noise.slider_force[:-1, 0], noise.slider_force[1:, 0])[0, 1]
    assert lag_one == pytest.approx(math.exp(-2 * math.pi * 2000.0 * PERIOD), abs=0.01)
    again = disturbance_signals(
        DisturbanceSettings(
            kind="white_noise", magnitude=3.0, start_time=0.0, bandwidth=2000.0, seed=4
        ),
        np.arange(200_000) * PERIOD,
        PERIOD,
    )
    np.testing.assert_array_equal(noise.slider_force, again.slider_force)


def test_actuator_lag_responds_with_its_time_constant(robot):
    """Logged motor force: F_(k+1) = F_cmd,k + (F_k - F_cmd,k) exp(-T / T_a) exactly."""
    lag = 5e-4
    result = simulate(
        robot,
        pd_controller(robot),
        tr.paper(),
        SimSettings(settle_time=0.0),
        effects=PlantEffects(actuator=ActuatorSettings(time_constant=lag)),
    )
    decay = math.exp(-PERIOD / lag)
    command = result.force  # the controller's saturated command as slider force
    predicted = command[:-1] + (result.applied_force[:-1] - command[:-1]) * decay
    np.testing.assert_allclose(result.applied_force[1:], predicted, rtol=1e-12, atol=1e-9)
    assert np.all(result.applied_force[0] == 0.0)  # the motors start at rest


def test_delay_shifts_the_applied_torque_by_whole_samples(robot):
    delay = 3
    result = simulate(
        robot,
        pd_controller(robot),
        tr.paper(),
        effects=PlantEffects(actuator=ActuatorSettings(delay_samples=delay)),
    )
    ratio = robot.parameters.transmission_ratio
    np.testing.assert_array_equal(result.applied_force[delay:], ratio * result.torque[:-delay])
    assert np.all(result.applied_force[:delay] == 0.0)


def test_torque_constant_error_scales_each_motor(robot):
    errors = (0.1, -0.2, 0.0)
    result = simulate(
        robot,
        pd_controller(robot),
        tr.paper(),
        effects=PlantEffects(actuator=ActuatorSettings(torque_constant_error=errors)),
    )
    ratio = robot.parameters.transmission_ratio
    np.testing.assert_allclose(
        result.applied_force, ratio * result.torque * (1 + np.array(errors)), rtol=1e-15
    )


def test_filtered_velocity_is_the_low_passed_difference(robot):
    rate = 3000.0
    settings = SimSettings(
        sensor=SensorSettings(velocity="filtered_difference", velocity_filter_rate=rate)
    )
    result = simulate(robot, pd_controller(robot), tr.paper(), settings)
    raw = np.vstack([np.zeros(3), np.diff(result.q_measured, axis=0) / PERIOD])
    alpha = math.exp(-rate * PERIOD)
    expected = np.zeros_like(raw)
    for k in range(1, len(raw)):
        expected[k] = alpha * expected[k - 1] + (1 - alpha) * raw[k]
    np.testing.assert_allclose(result.q_dot_measured, expected, rtol=1e-12, atol=1e-12)


def test_bad_effect_settings_name_their_key():
    with pytest.raises(ValueError, match=r"friction.static = .* each >= friction.coulomb"):
        FrictionSettings(law="stribeck", static=(1.0, 1.0, 1.0))
    with pytest.raises(ValueError, match="actuator.torque_constant_error"):
        ActuatorSettings(torque_constant_error=(-1.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="disturbance.kind = 'gust'"):
        DisturbanceSettings(kind="gust")
    with pytest.raises(ValueError, match=r"friction.coulomb = .* each > 0 for LuGre"):
        FrictionSettings(law="lugre", coulomb=(0.0, 1.0, 1.0))


def test_random_effects_with_equal_seeds_are_independent(robot):
    """Sensor, disturbance and torque noise each draw from their own stream."""
    n = 20_000
    effects = PlantEffects(
        disturbance=DisturbanceSettings(
            kind="white_noise", magnitude=1.0, start_time=0.0, bandwidth=1e5
        ),
        actuator=ActuatorSettings(torque_noise=1.0),
    )
    plant = _plant(robot, effects, n)
    from prr_experiments.sim.run_records import sensor_model

    sensor = sensor_model(SimSettings(sensor=SensorSettings(position_noise=1e-3)), robot, n)
    streams = [
        plant.disturbance.slider_force[:, 0],
        plant.actuator.torque_noise[:, 0],
        sensor.position_noise[:, 0],
    ]
    correlations = np.corrcoef(streams)
    assert np.all(np.abs(correlations[np.triu_indices(3, 1)]) < 0.05), correlations


def test_scalar_friction_values_mean_every_leg(robot):
    settings = FrictionSettings(law="coulomb", coulomb=5.0, viscous=0.0)
    force, _ = _friction(settings, [1.0, -1.0, 1.0])
    np.testing.assert_allclose(force, 5.0 * np.tanh(1.0 / 1e-3) * np.array([1, -1, 1]))
    assert ActuatorSettings(torque_constant_error=0.1).torque_constant_error == (0.1, 0.1, 0.1)
