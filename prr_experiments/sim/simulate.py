"""Run one closed-loop simulation: :func:`simulate` = :func:`execute` of :func:`prepare_run`."""

from __future__ import annotations

from prr_experiments.control import Controller
from prr_experiments.control.controllers import CONTROL_STATUS_TEXT
from prr_experiments.control.records import ControlStatus
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import loop
from prr_experiments.sim.effects import PlantEffects
from prr_experiments.sim.plants import ModelPlant, ScipyPlant, run_stepped_loop
from prr_experiments.sim.records import LoopOutcome, RunStatus, new_run_log
from prr_experiments.sim.result import SimulationResult
from prr_experiments.sim.settings import PayloadSettings, SimSettings
from prr_experiments.sim.setup import RunSetup, detail_text, prepare_run


def simulate(
    robot: PRRRobot,
    controller: Controller,
    trajectory,
    settings: SimSettings | None = None,
    payload: PayloadSettings | None = None,
    effects: PlantEffects | None = None,
) -> SimulationResult:
    """Simulate the sampled-data closed loop of ``controller`` on the plant ``robot``.

    Parameters
    ----------
    robot : PRRRobot
        The plant: geometry and nominal parameters; ``payload`` is added to its platform.
    controller : Controller
        Built for ``settings.control_rate``; not modified (the run starts from a fresh
        :meth:`~prr_experiments.control.Controller.initial_state` with the reference's start
        pose as its forward-kinematics warm start).
    trajectory
        Any trajectory of :mod:`prr_experiments.trajectories`.
    settings, payload, effects
        Defaults: :class:`SimSettings`, no payload, the ideal plant (no friction but the
        robot's viscous one, no disturbance, ideal actuators).

    Returns
    -------
    SimulationResult
        Status ``completed``, or the failure with its reason and the signals up to it.

    Raises
    ------
    RunSetupError
        The run cannot start (checked before anything is simulated): the reference leaves the
        usable workspace, the initial offset is unusable, or the controller's sampling period
        does not match ``settings.control_rate``.
    """
    return execute(prepare_run(robot, controller, trajectory, settings, payload, effects))


def make_plant(setup: RunSetup):
    """The :class:`~prr_experiments.sim.plants.Plant` of ``setup.settings`` (``plant`` and
    ``integrator``)."""
    settings = setup.settings
    period = settings.control_period
    if settings.plant == "mujoco":
        from prr_experiments.mujoco.plant import MujocoPlant

        return MujocoPlant(setup.robot, setup.plant, setup.initial_state, period)
    if settings.integrator == "scipy":
        return ScipyPlant(setup.plant, setup.initial_state, period, settings.rtol, settings.atol)
    return ModelPlant(setup.plant, setup.initial_state, period, settings.substeps)


def execute(setup: RunSetup) -> SimulationResult:
    """Run a prepared setup: the compiled loop for our RK4 plant, else the stepped loop."""
    settings = setup.settings
    state = setup.controller.initial_state(setup.references.pose[0])
    log = new_run_log(setup.times.size)
    metadata = {"integrator": settings.integrator, "substeps": settings.substeps, "plant": "model"}
    if settings.integrator == "rk4" and settings.plant == "model":
        outcome = loop.run_closed_loop(
            setup.plant,
            setup.sensor,
            setup.params,
            state,
            setup.references,
            setup.initial_state,
            settings.substeps,
            log,
        )
    else:
        plant = make_plant(setup)
        outcome = run_stepped_loop(
            plant, setup.plant, setup.sensor, setup.params, state, setup.references, log
        )
        if hasattr(plant, "metadata"):
            metadata = plant.metadata(int(outcome.samples))
    return assemble_result(setup, outcome, log, metadata)


def failure_reason(outcome: LoopOutcome, times) -> str:
    """Words for how a run failed ("" if it completed)."""
    status = RunStatus(outcome.status)
    if status == RunStatus.COMPLETED:
        return ""
    when = times[min(int(outcome.samples), times.size - 1)]
    if status in (RunStatus.FK_FAILED, RunStatus.CONTROLLER_FAILED):
        what = CONTROL_STATUS_TEXT[ControlStatus(outcome.control_status)]
    else:
        what = detail_text(int(outcome.plant_detail), int(outcome.leg))
    return f"{status.name.lower()} at t = {when:.6g} s: {what}"


def assemble_result(setup: RunSetup, outcome: LoopOutcome, log, metadata) -> SimulationResult:
    """The :class:`SimulationResult` of the first ``outcome.samples`` rows of ``log``."""
    done = int(outcome.samples)
    signals = {name: values[:done] for name, values in log.signals._asdict().items()}
    controller = setup.controller
    estimator = controller.estimator.mode if controller.estimator is not None else "none"
    return SimulationResult(
        time=setup.times[:done],
        pose=log.pose[:done],
        pose_rate=log.pose_rate[:done],
        pose_desired=setup.reference_array[:done, :3],
        pose_rate_desired=setup.reference_array[:done, 3:6],
        q=log.q[:done],
        q_dot=log.q_dot[:done],
        applied_force=log.applied_force[:done],
        friction_force=log.friction_force[:done],
        q_measured=log.q_measured[:done],
        q_dot_measured=log.q_dot_measured[:done],
        theta_hat=log.theta_hat[:done],
        gain_diagonal=log.gain_diagonal[:done],
        status=RunStatus(outcome.status).name.lower(),
        reason=failure_reason(outcome, setup.times),
        controller=controller.kind,
        estimator=estimator,
        oracle=controller.is_oracle,
        theta_true=setup.theta_true,
        theta_nominal=controller.model.theta,
        control_rate=setup.settings.control_rate,
        metadata=metadata,
        **signals,
    )
