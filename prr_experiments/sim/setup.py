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
from dataclasses import dataclass

import numpy as np

from prr_experiments.control import Controller
from prr_experiments.control.records import ControllerParams, EstimatorMode
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.model import _format_pose
from prr_experiments.sim.effects import (
    IDEAL_EFFECTS,
    PlantEffects,
    actuator_model,
    disturbance_signals,
    friction_model,
)
from prr_experiments.sim.loop import first_bad_pose
from prr_experiments.sim.plant_dynamics import STATE_SIZE
from prr_experiments.sim.records import (
    FrictionLaw,
    HealthLimits,
    PayloadSchedule,
    PlantDetail,
    PlantModel,
    References,
    SensorModel,
    VelocitySource,
)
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


@dataclass(frozen=True)
class Replicate:
    """What differs between the replicates of a run: the seeds of its random effects and the
    records they make (and the controller, when the model error is random)."""

    index: int
    seeds: dict
    controller: Controller
    plant: PlantModel
    sensor: SensorModel
    params: ControllerParams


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
        ``settings.max_step`` and the friction law (:mod:`prr_experiments.sim.stepping`).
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
) -> RunSetup:
    """Check and assemble one run (nothing is simulated).

    ``controller`` may be one controller per replicate (a random model error), else the one
    controller runs every replicate.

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
    controllers = _checked_controllers(controller, settings)
    times = sample_times(settings.run_duration(trajectory), settings.control_rate)
    reference_array = reference_samples(trajectory, times)
    try:
        check_reference(robot, settings, times, reference_array)
    except TrajectoryError as error:
        raise UnusableTrajectoryError("trajectory", str(error)) from error
    initial_state = _initial_state(robot, settings, reference_array)
    schedule = payload_schedule(robot, payload, settings.control_period)
    replicates = []
    for index in range(settings.replicates):
        own = controllers[index] if len(controllers) > 1 else controllers[0]
        plant = plant_model(robot, settings, schedule, effects, times, index)
        replicates.append(
            Replicate(
                index=index,
                seeds=_seeds(settings, effects, index),
                controller=own,
                plant=plant,
                sensor=sensor_model(settings, robot, times.size, index),
                params=_run_params(own, settings, schedule, plant.friction),
            )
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
        substeps=_substeps(settings, first.plant, reference_array),
    )
