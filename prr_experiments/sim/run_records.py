"""The compiled records of one robot in one run: its plant (:func:`plant_model`, with the
payload's :func:`payload_schedule`), its sensors (:func:`sensor_model`) and the true parameters
a run reports (:func:`true_parameters`)."""

from __future__ import annotations

import math

import numpy as np

from prr_experiments.robot import PRRRobot
from prr_experiments.sim.effects import (
    IDEAL_EFFECTS,
    PlantEffects,
    actuator_model,
    disturbance_signals,
    friction_model,
)
from prr_experiments.sim.records import (
    FrictionLaw,
    HealthLimits,
    PayloadSchedule,
    PlantModel,
    SensorModel,
    VelocitySource,
)
from prr_experiments.sim.settings import PayloadSettings, SimSettings


def plant_model(
    robot: PRRRobot,
    settings: SimSettings,
    payload: PayloadSchedule,
    effects: PlantEffects | None = None,
    times: np.ndarray | None = None,
    seed_offset: int = 0,
) -> PlantModel:
    """The compiled plant of ``robot``: the run's true parameters, its real-world effects over
    the sample ``times`` (``seed_offset``: the replicate) and the health limits."""
    effects = IDEAL_EFFECTS if effects is None else effects
    times = np.zeros(1) if times is None else times
    period = settings.control_period
    limits = HealthLimits(
        float(robot.guide_singularity_threshold),
        float(robot.platform_singularity_threshold),
        float(settings.divergence_speed),
    )
    return PlantModel(
        geometry=robot.geometry_record,
        payload=payload,
        friction=friction_model(effects.friction, robot.parameters.viscous_friction),
        disturbance=disturbance_signals(effects.disturbance, times, period, seed_offset),
        actuator=actuator_model(
            effects.actuator, robot.parameters.transmission_ratio, times.size, seed_offset
        ),
        limits=limits,
    )


def payload_schedule(robot: PRRRobot, payload: PayloadSettings, period: float) -> PayloadSchedule:
    """The plant's true parameters over the run (the one place a payload is applied)."""
    loaded = robot.parameters.with_payload(payload.mass, payload.inertia).theta()
    if payload.step_time is None:
        return PayloadSchedule(loaded, loaded, 0)
    step_index = int(math.ceil(payload.step_time / period - 1e-9))
    return PayloadSchedule(robot.theta, loaded, step_index)


def sensor_model(
    settings: SimSettings, robot: PRRRobot, n: int, seed_offset: int = 0
) -> SensorModel:
    """The sensors of ``settings.sensor`` over ``n`` samples, noise drawn from its seed
    (plus ``seed_offset``, the replicate)."""
    sensor = settings.sensor
    rng = np.random.default_rng(sensor.seed + seed_offset)
    position_noise = np.zeros((n, 3))
    velocity_noise = np.zeros((n, 3))
    if sensor.position_noise > 0:
        position_noise[:] = sensor.position_noise * rng.standard_normal((n, 3))
    if sensor.velocity_noise > 0:
        velocity_noise[:] = sensor.velocity_noise * rng.standard_normal((n, 3))
    resolution = (
        robot.parameters.screw_lead / sensor.encoder_counts if sensor.encoder_counts else 0.0
    )
    source = {
        "exact": VelocitySource.EXACT,
        "difference": VelocitySource.DIFFERENCE,
        "filtered_difference": VelocitySource.FILTERED_DIFFERENCE,
    }[sensor.velocity]
    return SensorModel(
        float(resolution),
        int(source),
        float(sensor.velocity_filter_rate),
        position_noise,
        velocity_noise,
    )


def true_parameters(theta: np.ndarray, friction, count: int) -> np.ndarray:
    """The plant's ``theta`` with ``count`` entries: ``theta`` (6,) and, for 12, the per-leg
    friction a controller's friction columns stand for: the Coulomb force (0 for the viscous
    law; for Stribeck and LuGre the best Coulomb-plus-viscous description, not exact) and the
    viscous coefficient beyond the shared ``f_v``."""
    if count <= theta.size:
        return theta[:count].copy()
    coulomb = friction.coulomb if friction.law != FrictionLaw.VISCOUS else np.zeros(3)
    return np.concatenate([theta, coulomb, friction.viscous - theta[5]])


def true_parameter_series(schedule, friction, count: int, samples: int) -> np.ndarray:
    """The plant's true parameters during each of the first ``samples`` control periods,
    shape (samples, count): :func:`true_parameters` of ``schedule.theta_before`` before the
    payload step's sample, of ``schedule.theta_after`` from it on (as the plants apply it)."""
    before = true_parameters(schedule.theta_before, friction, count)
    after = true_parameters(schedule.theta_after, friction, count)
    stepped = np.arange(samples) >= schedule.step_index
    return np.where(stepped[:, None], after, before)
