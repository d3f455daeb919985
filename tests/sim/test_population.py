"""A population of robots (SPEC 16, ``prr_experiments/sim/population.py``): the draws follow
the documented distributions, a robot is the same for every controller and rerunnable alone,
and the draw reaches the plant (and only the plant)."""

import math
from dataclasses import replace

import numpy as np
import pytest

from prr_experiments.experiment import build_experiment, load_config, run_experiment
from prr_experiments.robot import PRRRobot
from prr_experiments.sim.effects import (
    ActuatorSettings,
    DisturbanceSettings,
    FrictionSettings,
    PlantEffects,
)
from prr_experiments.sim.population import (
    MASS_NAMES,
    PopulationSettings,
    draw_robot,
    drawn_effects,
    drawn_plant,
    drawn_robot,
)

SETTINGS = PopulationSettings(robots=True, seed=123)
COUNT = 4000


def _uniform_moments(samples, low, high):
    """The sample mean within 4.5 standard errors of ``(low + high) / 2``, the sample variance
    within 6 % of ``(high - low)^2 / 12`` (4.5 of its standard errors at this count), and
    every sample inside ``[low, high]``."""
    samples = np.asarray(samples)
    mean, variance = (low + high) / 2, (high - low) ** 2 / 12
    assert abs(samples.mean() - mean) < 4.5 * math.sqrt(variance / samples.size)
    assert samples.var(ddof=1) == pytest.approx(variance, rel=0.06)
    assert samples.min() >= low and samples.max() <= high


def test_draws_follow_the_documented_distributions():
    draws = [draw_robot(SETTINGS, r) for r in range(COUNT)]
    for column in range(len(MASS_NAMES)):
        _uniform_moments([d.mass_factors[column] for d in draws], 0.9, 1.1)
    for leg in range(3):
        _uniform_moments([d.coulomb[leg] for d in draws], 0.0, 15.0)
        _uniform_moments([d.viscous_factors[leg] for d in draws], 0.5, 1.5)
        angle = math.radians(0.2)
        _uniform_moments([d.guide_angle_offsets[leg] for d in draws], -angle, angle)
        _uniform_moments([d.link_length_errors[leg] for d in draws], -2e-4, 2e-4)
        _uniform_moments([d.torque_constant_factors[leg] for d in draws], 0.97, 1.03)
    _uniform_moments([d.disturbance_shift for d in draws], -0.02, 0.02)
    _uniform_moments([d.disturbance_factor for d in draws], 0.8, 1.2)
    # Independent components: the sample correlation of any two is within 4.5 / sqrt(n) of 0.
    table = np.array([list(d.columns().values())[1:] for d in draws])
    correlation = np.corrcoef(table, rowvar=False)
    off_diagonal = correlation[~np.eye(correlation.shape[0], dtype=bool)]
    assert np.abs(off_diagonal).max() < 4.5 / math.sqrt(COUNT)


def test_replicate_r_is_the_robot_of_seed_s_plus_r():
    shifted = replace(SETTINGS, seed=SETTINGS.seed + 5)
    for r in range(4):
        assert draw_robot(SETTINGS, r + 5).columns() == draw_robot(shifted, r).columns()
    assert draw_robot(SETTINGS, 0).columns() != draw_robot(SETTINGS, 1).columns()
    assert draw_robot(SETTINGS, 7).columns()["robot_seed"] == 130


def test_the_draw_reaches_the_robot():
    robot = PRRRobot.default()
    draw = draw_robot(SETTINGS, 3)
    plant = drawn_robot(robot, draw)
    for name, factor in zip(MASS_NAMES, draw.mass_factors, strict=True):
        assert getattr(plant.parameters, name) == pytest.approx(
            getattr(robot.parameters, name) * factor, rel=1e-15
        )
    nominal, drawn = robot.geometry.guide_directions, plant.geometry.guide_directions
    cross = nominal[:, 0] * drawn[:, 1] - nominal[:, 1] * drawn[:, 0]
    turned = np.arctan2(cross, np.sum(nominal * drawn, axis=1))
    np.testing.assert_allclose(turned, draw.guide_angle_offsets, rtol=1e-9, atol=1e-15)
    np.testing.assert_allclose(
        plant.geometry.link_lengths, robot.link_length + draw.link_length_errors, rtol=1e-15
    )
    np.testing.assert_array_equal(plant.geometry.guide_points, robot.geometry.guide_points)
    assert plant.parameters.screw_lead == robot.parameters.screw_lead


def test_the_draw_adds_to_the_runs_own_effects():
    draw = draw_robot(SETTINGS, 11)
    viscous = 1.3e-4
    # No dry friction: the Coulomb law with the drawn forces and the scaled robot f_v.
    plain = drawn_effects(PlantEffects(), draw, SETTINGS, viscous)
    assert plain.friction.law == "coulomb"
    np.testing.assert_allclose(plain.friction.coulomb, draw.coulomb, rtol=1e-15)
    np.testing.assert_allclose(plain.friction.coulomb_velocity, 1e-3)
    np.testing.assert_allclose(plain.friction.viscous, viscous * draw.viscous_factors)
    # A Stribeck condition: the curve moves up (F_c and F_s), its own viscous part scaled.
    own = FrictionSettings(law="stribeck", viscous=(2.0, 3.0, 4.0))
    effects = PlantEffects(
        friction=own,
        disturbance=DisturbanceSettings(kind="step", magnitude=16.0, start_time=0.01),
        actuator=ActuatorSettings(torque_constant_error=(0.05, 0.0, -0.05)),
    )
    drawn = drawn_effects(effects, draw, SETTINGS, viscous)
    np.testing.assert_allclose(drawn.friction.coulomb, np.add(own.coulomb, draw.coulomb))
    np.testing.assert_allclose(drawn.friction.static, np.add(own.static, draw.coulomb))
    np.testing.assert_allclose(drawn.friction.viscous, np.multiply((2, 3, 4), draw.viscous_factors))
    gains = 1 + np.asarray(drawn.actuator.torque_constant_error)
    np.testing.assert_allclose(gains, np.multiply((1.05, 1.0, 0.95), draw.torque_constant_factors))
    assert drawn.disturbance.magnitude == pytest.approx(16.0 * draw.disturbance_factor)
    assert drawn.disturbance.start_time == max(0.0, 0.01 + draw.disturbance_shift)
    # A start moved below 0 stays at 0; no disturbance stays none.
    early = replace(draw, disturbance_shift=-0.015)
    assert drawn_effects(effects, early, SETTINGS, viscous).disturbance.start_time == 0.0
    assert plain.disturbance == PlantEffects().disturbance


def test_without_a_population_every_replicate_is_the_configs_robot():
    robot, effects = PRRRobot.default(), PlantEffects()
    assert drawn_plant(robot, effects, PopulationSettings(), 4) == (robot, effects, None)


def _replicate_rows(arm, *overrides):
    config = load_config(
        [
            "trajectory=paper",
            f"controller={arm}",
            "estimator=none",
            "population=robots",
            "population.seed=500",
            "sim.torque_limit=5",
            "output.timeseries=false",
            *overrides,
        ]
    )
    outcome = run_experiment(config)
    return outcome.replicate_metrics or [outcome.metrics]


def test_a_robot_is_the_same_for_every_controller_and_rerunnable_alone():
    rows = {arm: _replicate_rows(arm, "sim.replicates=3") for arm in ("as", "pd")}
    draws = {
        arm: [{k: v for k, v in row.items() if k.startswith("robot_")} for row in arm_rows]
        for arm, arm_rows in rows.items()
    }
    assert draws["as"] == draws["pd"]
    assert [row["robot_seed"] for row in rows["as"]] == [500, 501, 502]
    # The robots differ, and so do their errors.
    assert len({row["position_err_rms_mm"] for row in rows["as"]}) == 3
    (alone,) = _replicate_rows("as", "sim.replicates=1", "sim.first_replicate=2")
    assert alone["robot_seed"] == 502
    for key, value in rows["as"][2].items():
        if key != "replicate" and isinstance(value, float) and math.isfinite(value):
            assert alone[key] == value, key


def test_the_controllers_model_stays_nominal():
    config = load_config(["population=robots", "sim.replicates=2", "controller=as"])
    built = build_experiment(config)
    nominal = PRRRobot.default()
    for replicate in built.setup.replicates:
        np.testing.assert_array_equal(replicate.params.theta_nominal, nominal.theta)
        assert replicate.robot.theta[0] != nominal.theta[0]  # the plant's platform mass differs
        np.testing.assert_array_equal(replicate.plant.payload.theta_after, replicate.robot.theta)


def test_the_mujoco_plant_is_refused_with_dry_friction_and_built_from_the_drawn_robot():
    from prr_experiments.config.build import ConfigError
    from prr_experiments.sim.mujoco.mjcf import build_mjcf
    from prr_experiments.sim.simulate import make_plant

    with pytest.raises(ConfigError, match="population.coulomb_max = 15.0: the MuJoCo plant"):
        build_experiment(load_config(["population=robots", "sim.plant=mujoco"]))
    config = load_config(["population=robots", "population.coulomb_max=0", "sim.plant=mujoco"])
    setup = build_experiment(config).setup
    (replicate,) = setup.replicates
    plant = make_plant(setup, replicate)
    text = build_mjcf(replicate.robot)
    for leg, length in enumerate(replicate.robot.geometry.link_lengths, start=1):
        assert f'<site name="link_end{leg}" pos="{length:.17g} 0 0"/>' in text
    assert plant.robot is replicate.robot
