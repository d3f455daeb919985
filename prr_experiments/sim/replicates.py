"""The replicates of a run (:func:`replicate_records`): what differs between them is the seeds
of the random effects, the records they make, the robot (a population's, SPEC 16) and the
controller (a random model error)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from prr_experiments.control import Controller
from prr_experiments.control.records import ControllerParams, EstimatorMode
from prr_experiments.robot import PRRRobot
from prr_experiments.sim.effects import PlantEffects
from prr_experiments.sim.population import PopulationSettings, RobotDraw, drawn_plant
from prr_experiments.sim.records import PlantModel, SensorModel
from prr_experiments.sim.run_records import (
    payload_schedule,
    plant_model,
    sensor_model,
    true_parameters,
)
from prr_experiments.sim.settings import PayloadSettings, SimSettings


@dataclass(frozen=True)
class Replicate:
    """One replicate of a run.

    Attributes
    ----------
    index : int
        Its number ``r`` (``sim.first_replicate`` onwards): every random effect uses seed
        ``s + r``.
    seeds : dict
        The seeds of its random effects.
    controller : Controller
        Its controller (its own when the model error is random).
    plant, sensor, params
        The compiled records it runs with.
    robot : PRRRobot
        The plant robot (a population's draw, or the config's robot).
    draw : RobotDraw or None
        The population's draw (None without one).
    """

    index: int
    seeds: dict
    controller: Controller
    plant: PlantModel
    sensor: SensorModel
    params: ControllerParams
    robot: PRRRobot | None = None
    draw: RobotDraw | None = None

    def columns(self) -> dict:
        """Its number, seeds and draw as flat columns of a replicate's row."""
        drawn = self.draw.columns() if self.draw is not None else {}
        return {"replicate": self.index, **self.seeds, **drawn}


def _run_params(
    controller: Controller, settings: SimSettings, schedule, friction
) -> ControllerParams:
    """The controller's parameters for this run: the torque limit of ``settings`` applied, the
    oracle's true parameters filled in (the controller itself is never written)."""
    params = controller.params
    if settings.torque_limit is not None:
        params = params._replace(
            torque_limit=np.minimum(params.torque_limit, settings.torque_limit)
        )
    if params.estimator.mode == EstimatorMode.ORACLE:
        # Simulation only: the oracle estimator is given the plant's true parameters.
        truth = true_parameters(schedule.theta_after, friction, params.theta_nominal.size)
        params = params._replace(estimator=params.estimator._replace(theta_true=truth))
    return params


def _seeds(settings: SimSettings, effects: PlantEffects, replicate: int) -> dict:
    return {
        "sensor_seed": settings.sensor.seed + replicate,
        "disturbance_seed": effects.disturbance.seed + replicate,
        "actuator_seed": effects.actuator.seed + replicate,
    }


def replicate_records(
    robot: PRRRobot,
    controllers: Sequence[Controller],
    settings: SimSettings,
    payload: PayloadSettings,
    effects: PlantEffects,
    population: PopulationSettings,
    times: np.ndarray,
) -> tuple[Replicate, ...]:
    """The ``settings.replicates`` replicates of a run, numbered from
    ``settings.first_replicate`` (``controllers``: one, or one per replicate)."""
    replicates = []
    first = settings.first_replicate
    for position, index in enumerate(range(first, first + settings.replicates)):
        own = controllers[position] if len(controllers) > 1 else controllers[0]
        plant_robot, plant_effects, draw = drawn_plant(robot, effects, population, index)
        schedule = payload_schedule(plant_robot, payload, settings.control_period)
        plant = plant_model(plant_robot, settings, schedule, plant_effects, times, index)
        replicates.append(
            Replicate(
                index=index,
                seeds=_seeds(settings, plant_effects, index),
                controller=own,
                plant=plant,
                sensor=sensor_model(settings, plant_robot, times.size, index),
                params=_run_params(own, settings, schedule, plant.friction),
                robot=plant_robot,
                draw=draw,
            )
        )
    return tuple(replicates)


def with_controllers(
    replicates: Sequence[Replicate], controllers: Sequence[Controller], settings: SimSettings
) -> tuple[Replicate, ...]:
    """``replicates`` with their controllers replaced by ``controllers`` (one, or one per
    replicate) and each controller's run parameters derived again from its replicate's plant
    (its payload schedule and friction), as :func:`replicate_records` derives them; the
    plants, sensors and draws are kept (they do not depend on the controller)."""
    changed = []
    for position, replicate in enumerate(replicates):
        own = controllers[position] if len(controllers) > 1 else controllers[0]
        plant = replicate.plant
        params = _run_params(own, settings, plant.payload, plant.friction)
        changed.append(replace(replicate, controller=own, params=params))
    return tuple(changed)
