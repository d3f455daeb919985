"""Run one closed-loop simulation: :func:`simulate`."""

from __future__ import annotations

import math

import numpy as np

from prr_experiments.control import Controller
from prr_experiments.control import layout as lay
from prr_experiments.control.controllers import CONTROL_STATUS_TEXT
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.model import _format_pose
from prr_experiments.sim import loop
from prr_experiments.sim.reference import ScipyPlant, run_stepped_loop
from prr_experiments.sim.result import STATUS_NAMES, SimulationResult
from prr_experiments.sim.settings import PayloadSettings, SimSettings
from prr_experiments.trajectories import TrajectoryError

DETAIL_TEXT = {
    loop.DETAIL_NOT_FINITE: "the state is no longer finite",
    loop.DETAIL_TOO_FAST: "the platform speed exceeds sim.divergence_speed",
    loop.DETAIL_UNREACHABLE: "leg {leg} cannot reach the platform",
    loop.DETAIL_STROKE: "slider {leg} left its stroke",
    loop.DETAIL_GUIDE: "link {leg} is nearly perpendicular to its guide (type i singularity)",
    loop.DETAIL_PLATFORM: "the platform is at a type ii singularity",
}


def _plant_limits(robot: PRRRobot, settings: SimSettings) -> np.ndarray:
    limits = np.empty(4)
    limits[loop.LIMIT_PLATFORM_RADIUS] = robot.geometry.platform_radius
    limits[loop.LIMIT_GUIDE] = robot.guide_singularity_threshold
    limits[loop.LIMIT_PLATFORM] = robot.platform_singularity_threshold
    limits[loop.LIMIT_SPEED] = settings.divergence_speed
    return limits


def sample_times(duration: float, control_rate: float) -> np.ndarray:
    """Control sample times ``k / control_rate`` covering ``[0, duration]``."""
    count = int(math.floor(duration * control_rate + 1e-9)) + 1
    return np.arange(count) / control_rate


def reference_samples(trajectory, times: np.ndarray) -> np.ndarray:
    """``(X_d, X_d_dot, X_d_ddot)`` at ``times`` as one (n, 9) array."""
    return np.ascontiguousarray(np.hstack(trajectory.evaluate(times)))


def check_reference(robot: PRRRobot, settings: SimSettings, times, references) -> None:
    """Raise :class:`TrajectoryError` naming the first sample's time and pose that is unusable."""
    limits = _plant_limits(robot, settings)
    index, status, detail, leg = loop.first_bad_pose(
        robot.packed_geometry,
        robot.link_length,
        limits,
        robot.geometry.stroke_limits,
        np.ascontiguousarray(references[:, :3]),
    )
    if index >= 0:
        try:
            robot.check_pose(references[index, :3])
            why = DETAIL_TEXT[detail].format(leg=leg + 1)
        except ValueError as error:
            why = str(error)
        raise TrajectoryError(
            f"trajectory is not usable at t = {times[index]:.6g} s, pose "
            f"{_format_pose(references[index, :3])}: {why}"
        )


def simulate(
    robot: PRRRobot,
    controller: Controller,
    trajectory,
    settings: SimSettings | None = None,
    payload: PayloadSettings | None = None,
) -> SimulationResult:
    """Simulate the sampled-data closed loop of ``controller`` on the plant ``robot``.

    Parameters
    ----------
    robot : PRRRobot
        The plant: geometry and nominal parameters; ``payload`` is added to its platform.
    controller : Controller
        Built for ``settings.control_rate``; reset here with the reference's start pose as its
        forward-kinematics warm start.
    trajectory
        Any trajectory of :mod:`prr_experiments.trajectories`.
    settings, payload
        Defaults: :class:`SimSettings` and no payload.

    Returns
    -------
    SimulationResult
        Status ``completed``, or the failure with its reason and the signals up to it.

    Raises
    ------
    TrajectoryError
        The reference leaves the usable workspace (checked before anything is simulated).
    ValueError
        The controller's sampling period does not match ``settings.control_rate``.
    """
    settings = SimSettings() if settings is None else settings
    payload = PayloadSettings() if payload is None else payload
    period = settings.control_period
    if not math.isclose(controller.control_period, period, rel_tol=1e-12):
        raise ValueError(
            f"controller period {controller.control_period:g} s does not match "
            f"sim.control_rate = {settings.control_rate:g} Hz"
        )
    duration = (
        settings.duration
        if settings.duration is not None
        else trajectory.duration + settings.settle_time
    )
    times = sample_times(duration, settings.control_rate)
    references = reference_samples(trajectory, times)
    check_reference(robot, settings, times, references)

    theta_loaded = robot.parameters.with_payload(payload.mass, payload.inertia).theta()
    if payload.step_time is None:
        theta_before, step_index = theta_loaded, 0
    else:
        theta_before, step_index = robot.theta, int(math.ceil(payload.step_time / period - 1e-9))
    if controller.is_oracle:
        controller.params[lay.PARAM_BLOCKS["theta_true"]] = theta_loaded
    if settings.torque_limit is not None:
        block = lay.PARAM_BLOCKS["torque_limit"]
        controller.params[block] = np.minimum(controller.params[block], settings.torque_limit)

    sensor_settings = settings.sensor
    rng = np.random.default_rng(sensor_settings.seed)
    noise = np.zeros((times.size, 6))
    if sensor_settings.position_noise > 0:
        noise[:, :3] = sensor_settings.position_noise * rng.standard_normal((times.size, 3))
    if sensor_settings.velocity_noise > 0:
        noise[:, 3:] = sensor_settings.velocity_noise * rng.standard_normal((times.size, 3))
    sensor = np.array(
        [
            robot.parameters.screw_lead / sensor_settings.encoder_counts
            if sensor_settings.encoder_counts
            else 0.0,
            1.0 if sensor_settings.velocity == "difference" else 0.0,
        ]
    )
    initial_state = np.concatenate([references[0, :3], references[0, 3:6]])
    if any(settings.initial_offset):
        initial_state[:3] += settings.initial_offset
        initial_state[3:] = 0.0  # at rest, off the reference
        try:
            robot.check_pose(initial_state[:3])
        except ValueError as error:
            raise ValueError(
                f"sim.initial_offset = {list(settings.initial_offset)}: {error}"
            ) from error
    controller.reset(references[0, :3])
    n = times.size
    logs = (
        np.zeros((n, 6)),
        np.zeros((n, 9)),
        np.zeros((n, lay.OUTPUT_SIZE)),
        np.zeros((n, 6)),
        np.zeros((n, 6)),
    )
    limits = _plant_limits(robot, settings)
    common = (
        robot.packed_geometry,
        robot.link_length,
        limits,
        robot.geometry.stroke_limits,
        theta_before,
        theta_loaded,
        step_index,
        initial_state,
    )
    control = (
        controller.model.packed_geometry,
        controller.model.link_length,
        controller.params,
        controller.state,
        references,
    )
    metadata = {"integrator": settings.integrator, "substeps": settings.substeps, "plant": "model"}
    if settings.integrator == "rk4" and settings.plant == "model":
        status, done, detail, leg = loop.run_closed_loop(
            *common, settings.substeps, sensor, noise, *control, *logs
        )
    else:
        if settings.plant == "mujoco":
            from prr_experiments.mujoco.plant import SteppedMujocoPlant

            plant = SteppedMujocoPlant(
                robot, period, theta_before, theta_loaded, step_index, initial_state
            )
        else:
            plant = ScipyPlant(
                robot.packed_geometry,
                robot.link_length,
                theta_before,
                theta_loaded,
                step_index,
                initial_state,
                period,
                settings.rtol,
                settings.atol,
            )
        status, done, detail, leg = run_stepped_loop(
            plant, *common[:4], sensor, noise, *control, logs
        )
        if settings.plant == "mujoco":
            residuals = plant.residuals[: max(int(done), 1)]
            metadata = {
                "integrator": "mujoco_rk4",
                "substeps": 1,
                "plant": "mujoco",
                "constraint_residual_max_m": float(np.max(residuals)),
            }
    return _assemble(
        times,
        references,
        logs,
        int(status),
        int(done),
        int(detail),
        int(leg),
        controller,
        theta_loaded,
        settings,
        metadata,
    )


def _assemble(
    times, references, logs, status, done, detail, leg, controller, theta, settings, metadata
):
    log_plant, log_sensor, log_output, log_theta, log_gain = (array[:done] for array in logs)
    name = STATUS_NAMES[status]
    if status == loop.RUN_COMPLETED:
        reason = ""
    else:
        when = times[min(done, times.size - 1)]
        if status in (loop.RUN_FK_FAILED, loop.RUN_CONTROLLER_FAILED):
            what = CONTROL_STATUS_TEXT[detail]
        else:
            what = DETAIL_TEXT[detail].format(leg=leg + 1)
        reason = f"{name} at t = {when:.6g} s: {what}"

    def block(name):
        return log_output[:, lay.OUTPUT_BLOCKS[name]]

    estimator = controller.estimator.mode if controller.estimator is not None else "none"
    return SimulationResult(
        time=times[:done],
        pose=log_plant[:, :3],
        pose_rate=log_plant[:, 3:],
        pose_desired=references[:done, :3],
        pose_rate_desired=references[:done, 3:6],
        pose_estimate=block("pose_estimate"),
        q=log_sensor[:, 6:9],
        q_measured=log_sensor[:, :3],
        q_dot_measured=log_sensor[:, 3:6],
        q_desired=block("q_desired"),
        q_dot_desired=block("q_dot_desired"),
        tracking_error=block("tracking_error"),
        synchronization_error=block("synchronization_error"),
        coupled_error=block("coupled_error"),
        sliding_variable=block("sliding_variable"),
        torque=block("torque"),
        force=block("force"),
        prediction_error=block("prediction_error"),
        theta_hat=log_theta,
        gain_diagonal=log_gain,
        status=name,
        reason=reason,
        controller=controller.kind,
        estimator=estimator,
        oracle=controller.is_oracle,
        theta_true=theta,
        theta_nominal=controller.model.theta,
        control_rate=settings.control_rate,
        metadata=metadata,
    )
