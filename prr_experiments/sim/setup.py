"""Validate and assemble everything a run needs, once: :func:`prepare_run` -> :class:`RunSetup`.

Everything that can be wrong with the combination of robot, controller, trajectory, settings
and payload is found here, before anything is simulated, and raised as :class:`RunSetupError`
naming the setting at fault. The records it builds are the run's own: the controller is never
written (its oracle parameters and the torque limit go into a run-specific copy of its
parameters).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np

from prr_experiments.control import Controller
from prr_experiments.control.records import ControllerParams
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.model import _format_pose
from prr_experiments.sim.effects import IDEAL_EFFECTS, PlantEffects
from prr_experiments.sim.loop import first_bad_pose
from prr_experiments.sim.plant_dynamics import STATE_SIZE
from prr_experiments.sim.population import NO_POPULATION, PopulationSettings
from prr_experiments.sim.records import (
    PayloadSchedule,
    PlantDetail,
    PlantModel,
    References,
    SensorModel,
)
from prr_experiments.sim.replicates import replicate_records, with_controllers
from prr_experiments.sim.run_records import plant_model
from prr_experiments.sim.settings import PayloadSettings, SimSettings
from prr_experiments.sim.stepping import peak_slider_speed, step_limit, substeps_for
from prr_experiments.trajectories import TrajectoryError

DETAIL_TEXT = {
    PlantDetail.NOT_FINITE: "the state is no longer finite",
    PlantDetail.TOO_FAST: "the platform speed exceeds sim.divergence_speed",
    PlantDetail.UNREACHABLE: "leg {leg} cannot reach the platform",
    PlantDetail.STROKE: "slider {leg} left its stroke",
    PlantDetail.GUIDE: "link {leg} is nearly perpendicular to its guide (type i singularity)",
    PlantDetail.PLATFORM: "the platform is at a type ii singularity",
}


def detail_text(detail: int, leg: int) -> str:
    """Words for a plant failure; ``leg`` is 0-based, -1 when no single leg is known."""
    if detail == PlantDetail.UNREACHABLE and leg < 0:
        return "a leg can no longer reach the platform (during the plant's integration)"
    return DETAIL_TEXT[PlantDetail(detail)].format(leg=leg + 1)


class RunSetupError(ValueError):
    """A run that cannot start; ``key`` names the setting at fault (``trajectory``,
    ``sim.initial_offset``, ``sim.control_rate``, ``sim.plant``)."""

    def __init__(self, key: str, message: str):
        super().__init__(message)
        self.key = key


class UnusableTrajectoryError(RunSetupError, TrajectoryError):
    """The reference leaves the usable workspace (key ``trajectory``)."""


def sample_times(duration: float, control_rate: float) -> np.ndarray:
    """Control sample times ``k / control_rate`` covering ``[0, duration]``."""
    count = int(math.floor(duration * control_rate + 1e-9)) + 1
    return np.arange(count) / control_rate


def reference_samples(trajectory, times: np.ndarray) -> np.ndarray:
    """``(X_d, X_d_dot, X_d_ddot)`` at ``times`` as one (n, 9) array."""
    return np.ascontiguousarray(np.hstack(trajectory.evaluate(times)))


def check_reference(robot: PRRRobot, settings: SimSettings, times, references) -> None:
    """Raise :class:`TrajectoryError` naming the first sample's time and pose that is unusable."""
    model = plant_model(robot, settings, PayloadSchedule(robot.theta, robot.theta, 0))
    index, status, detail, leg = first_bad_pose(model, np.ascontiguousarray(references[:, :3]))
    if index >= 0:
        try:
            robot.check_pose(references[index, :3])
            why = detail_text(detail, leg)
        except ValueError as error:
            why = str(error)
        raise TrajectoryError(
            f"trajectory is not usable at t = {times[index]:.6g} s, pose "
            f"{_format_pose(references[index, :3])}: {why}"
        )


@dataclass(frozen=True)
class RunSetup:
    """A validated run, ready for :func:`prr_experiments.sim.simulate.execute`.

    Attributes
    ----------
    robot, controller, settings, payload
        What the run was prepared from (never modified).
    times : ndarray, shape (n,)
        Control sample times (s).
    reference_array : ndarray, shape (n, 9)
        ``X_d, X_d_dot, X_d_ddot`` at the samples.
    references : References
        The same, as the compiled loop reads it.
    plant : PlantModel
        The plant: geometry, the true parameters over the run, health limits.
    sensor : SensorModel
    params : ControllerParams
        The controller's parameters for this run (torque limit of ``settings`` applied; the
        oracle's true parameters filled in).
    initial_state : ndarray, shape (9,)
        The plant's ``(X, X_dot, z)`` at the first sample (bristles at rest).
    effects : PlantEffects
        The plant's real-world effects.
    replicates : tuple of Replicate
        ``settings.replicates`` of them; ``plant``, ``sensor``, ``params`` above are replicate
        0's.
    substeps : int
        RK4 steps per control period: ``settings.substeps``, or derived from
        ``settings.max_step`` and the friction law (:mod:`prr_experiments.sim.stepping`; the
        most any replicate's plant needs).
    """

    robot: PRRRobot
    controller: Controller
    settings: SimSettings
    payload: PayloadSettings
    times: np.ndarray
    reference_array: np.ndarray
    references: References
    plant: PlantModel
    sensor: SensorModel
    params: ControllerParams
    initial_state: np.ndarray
    effects: PlantEffects
    replicates: tuple = ()
    substeps: int = 1

    @property
    def theta_true(self) -> np.ndarray:
        """The plant's parameters after any payload step (6,)."""
        return self.plant.payload.theta_after


def _checked_controllers(controller, settings: SimSettings) -> tuple[Controller, ...]:
    """One controller, or one per replicate, each with the settings' control period."""
    controllers = tuple(controller) if isinstance(controller, list | tuple) else (controller,)
    if len(controllers) not in (1, settings.replicates):
        raise RunSetupError(
            "sim.replicates",
            f"{len(controllers)} controllers for sim.replicates = {settings.replicates}",
        )
    period = settings.control_period
    if not math.isclose(controllers[0].control_period, period, rel_tol=1e-12):
        raise RunSetupError(
            "sim.control_rate",
            f"controller period {controllers[0].control_period:g} s does not match "
            f"sim.control_rate = {settings.control_rate:g} Hz",
        )
    for other in controllers[1:]:
        if not math.isclose(other.control_period, period, rel_tol=1e-12):
            raise RunSetupError("sim.control_rate", "the replicates' controllers differ in period")
    return controllers


def _initial_state(robot: PRRRobot, settings: SimSettings, reference_array) -> np.ndarray:
    """The plant's ``(X, X_dot, z)`` at the first sample: on the reference, or at rest off it
    by ``settings.initial_offset`` (checked)."""
    initial_state = np.zeros(STATE_SIZE)
    initial_state[:6] = reference_array[0, :6]
    if any(settings.initial_offset):
        initial_state[:3] += settings.initial_offset
        initial_state[3:6] = 0.0  # at rest, off the reference
        try:
            robot.check_pose(initial_state[:3])
        except ValueError as error:
            raise RunSetupError(
                "sim.initial_offset",
                f"sim.initial_offset = {list(settings.initial_offset)} is not allowed: the plant "
                f"would start at an unusable pose: {error}",
            ) from error
    return initial_state


def _substeps(settings: SimSettings, plant: PlantModel, reference_array) -> int:
    """RK4 steps per control period: ``sim.substeps``, or derived from the run's friction and
    the reference's peak slider speed (:mod:`prr_experiments.sim.stepping`)."""
    if settings.substeps is not None:
        return int(settings.substeps)
    speed = peak_slider_speed(
        plant.geometry,
        np.ascontiguousarray(reference_array[:, 0:3]),
        np.ascontiguousarray(reference_array[:, 3:6]),
    )
    limit = step_limit(settings.max_step, plant.friction, speed)
    return int(substeps_for(settings.control_period, limit))


def prepare_run(
    robot: PRRRobot,
    controller: Controller | Sequence[Controller],
    trajectory,
    settings: SimSettings | None = None,
    payload: PayloadSettings | None = None,
    effects: PlantEffects | None = None,
    population: PopulationSettings | None = None,
) -> RunSetup:
    """Check and assemble one run (nothing is simulated).

    ``controller`` may be one controller per replicate (a random model error), else the one
    controller runs every replicate. With ``population`` (:mod:`prr_experiments.sim.population`)
    every replicate's plant is a robot of its own; the reference is checked on ``robot``.

    Raises
    ------
    RunSetupError
        The controller's period does not match ``settings.control_rate``; the reference leaves
        the usable workspace (``key`` ``"trajectory"``); the initial offset starts the plant at
        an unusable pose; the MuJoCo plant cannot run the chosen effects.
    """
    settings = SimSettings() if settings is None else settings
    payload = PayloadSettings() if payload is None else payload
    effects = IDEAL_EFFECTS if effects is None else effects
    if settings.plant == "mujoco" and (problem := effects.mujoco_problem()):
        raise RunSetupError("sim.plant", f"sim.plant = 'mujoco' is not allowed with {problem}")
    population = NO_POPULATION if population is None else population
    if settings.plant == "mujoco" and population.robots and population.coulomb_max > 0:
        raise RunSetupError(
            "sim.plant",
            "sim.plant = 'mujoco' is not allowed with population = 'robots' and "
            f"population.coulomb_max = {population.coulomb_max!r}: the MuJoCo plant has viscous "
            "friction only (allowed: population.coulomb_max=0, or sim.plant=model)",
        )
    controllers = _checked_controllers(controller, settings)
    times = sample_times(settings.run_duration(trajectory), settings.control_rate)
    reference_array = reference_samples(trajectory, times)
    try:
        check_reference(robot, settings, times, reference_array)
    except TrajectoryError as error:
        raise UnusableTrajectoryError("trajectory", str(error)) from error
    initial_state = _initial_state(robot, settings, reference_array)
    replicates = replicate_records(
        robot, controllers, settings, payload, effects, population, times
    )
    first = replicates[0]
    references = References(
        np.ascontiguousarray(reference_array[:, 0:3]),
        np.ascontiguousarray(reference_array[:, 3:6]),
        np.ascontiguousarray(reference_array[:, 6:9]),
    )
    return RunSetup(
        robot=robot,
        controller=controllers[0],
        settings=settings,
        payload=payload,
        times=times,
        reference_array=reference_array,
        references=references,
        plant=first.plant,
        sensor=first.sensor,
        params=first.params,
        initial_state=initial_state,
        effects=effects,
        replicates=tuple(replicates),
        substeps=max(_substeps(settings, one.plant, reference_array) for one in replicates),
    )


def with_controller(setup: RunSetup, controller: Controller | Sequence[Controller]) -> RunSetup:
    """``setup`` run by another ``controller`` (one, or one per replicate) of the same control
    period: what :func:`prepare_run` would give with it, without checking and sampling the
    reference, the plant and the replicates' robots again (none depends on the controller).
    ``prr-tune`` runs each trial's gains this way (:mod:`prr_experiments.tuning.composition`).

    Raises
    ------
    RunSetupError
        As :func:`prepare_run`: the controllers' count or period does not fit ``setup``.
    """
    controllers = _checked_controllers(controller, setup.settings)
    replicates = with_controllers(setup.replicates, controllers, setup.settings)
    return replace(
        setup, controller=controllers[0], params=replicates[0].params, replicates=replicates
    )
