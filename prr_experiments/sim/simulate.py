"""Run one closed-loop simulation: :func:`simulate` = :func:`execute` of :func:`prepare_run`."""

from __future__ import annotations

import numba
from numba.typed import List

from prr_experiments.control import Controller
from prr_experiments.control.controller import CONTROL_STATUS_TEXT
from prr_experiments.control.records import ControlStatus
from prr_experiments.robot import PRRRobot
from prr_experiments.sim import loop
from prr_experiments.sim.effects import PlantEffects
from prr_experiments.sim.interrupts import compiled_calls
from prr_experiments.sim.records import LoopOutcome, RunStatus, new_run_log
from prr_experiments.sim.replicates import Replicate
from prr_experiments.sim.result import SimulationResult
from prr_experiments.sim.run_records import true_parameter_series, true_parameters
from prr_experiments.sim.settings import PayloadSettings, SimSettings
from prr_experiments.sim.setup import RunSetup, detail_text, prepare_run
from prr_experiments.sim.stepped_plants import ModelPlant, ScipyPlant, run_stepped_loop


def simulate(
    robot: PRRRobot,
    controller: Controller,
    trajectory,
    settings: SimSettings | None = None,
    payload: PayloadSettings | None = None,
    effects: PlantEffects | None = None,
) -> SimulationResult:
    """Simulate the sampled-data closed loop of ``controller`` on the plant ``robot`` (the first
    replicate; :func:`execute_replicates` of :func:`prepare_run` runs them all).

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


def make_plant(setup: RunSetup, replicate: Replicate | None = None):
    """The :class:`~prr_experiments.sim.stepped_plants.Plant` of ``setup.settings`` (``plant`` and
    ``integrator``) for ``replicate`` (default the first)."""
    settings = setup.settings
    period = settings.control_period
    replicate = replicate or setup.replicates[0]
    model = replicate.plant
    if settings.plant == "mujoco":
        from prr_experiments.sim.mujoco.plant import MujocoPlant

        # The replicate's own robot: a population's draw is built into its MJCF too.
        robot = replicate.robot if replicate.robot is not None else setup.robot
        return MujocoPlant(robot, model, setup.initial_state, period)
    if settings.integrator == "scipy":
        return ScipyPlant(model, setup.initial_state, period, settings.rtol, settings.atol)
    return ModelPlant(model, setup.initial_state, period, setup.substeps)


def _compiled(setup: RunSetup) -> bool:
    return setup.settings.integrator == "rk4" and setup.settings.plant == "model"


def _metadata(setup: RunSetup) -> dict:
    settings = setup.settings
    return {"integrator": settings.integrator, "substeps": setup.substeps, "plant": "model"}


def _run_one(setup: RunSetup, replicate: Replicate) -> SimulationResult:
    state = replicate.controller.initial_state(setup.references.pose[0])
    log = new_run_log(setup.times.size, replicate.params.theta_nominal.size)
    metadata = _metadata(setup)
    if _compiled(setup):
        with compiled_calls():
            outcome = loop.run_closed_loop(
                replicate.plant,
                replicate.sensor,
                replicate.params,
                state,
                setup.references,
                setup.initial_state,
                setup.substeps,
                log,
            )
    else:
        plant = make_plant(setup, replicate)
        with compiled_calls():
            outcome = run_stepped_loop(
                plant, replicate.plant, replicate.sensor, replicate.params, state,
                setup.references, log,
            )  # fmt: skip
        if hasattr(plant, "metadata"):
            metadata = plant.metadata(int(outcome.samples))
    return assemble_result(setup, outcome, log, metadata, replicate)


def execute(setup: RunSetup) -> SimulationResult:
    """Run a prepared setup's first replicate: the compiled loop for our RK4 plant, else the
    stepped loop (scipy, MuJoCo)."""
    return _run_one(setup, setup.replicates[0])


def execute_replicates(setup: RunSetup) -> list[SimulationResult]:
    """Run every replicate of a prepared setup: one after another (each :func:`execute`'s
    compiled call), or, on our RK4 plant with ``settings.threads`` more than 1, all in one
    compiled call on that many threads (:func:`~prr_experiments.sim.loop.run_replicates_parallel`;
    the results are the same)."""
    threads = min(setup.settings.threads, len(setup.replicates), numba.config.NUMBA_NUM_THREADS)
    if threads <= 1 or not _compiled(setup):
        # A Python loop over the one compiled loop: a compiled loop over the replicates cost a
        # compilation of its own and of the typed lists (16 s of CPU, issue 23) to save one
        # call from Python per replicate.
        return [_run_one(setup, replicate) for replicate in setup.replicates]
    plants, sensors, params, states, logs = List(), List(), List(), List(), List()
    for replicate in setup.replicates:
        plants.append(replicate.plant)
        sensors.append(replicate.sensor)
        params.append(replicate.params)
        states.append(replicate.controller.initial_state(setup.references.pose[0]))
        logs.append(new_run_log(setup.times.size, replicate.params.theta_nominal.size))
    numba.set_num_threads(threads)
    with compiled_calls():
        outcomes = loop.run_replicates_parallel(
            plants, sensors, params, states, setup.references, setup.initial_state,
            setup.substeps, logs,
        )  # fmt: skip
    return [
        assemble_result(setup, LoopOutcome(*row), log, _metadata(setup), replicate)
        for row, log, replicate in zip(outcomes.tolist(), logs, setup.replicates, strict=True)
    ]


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


def assemble_result(
    setup: RunSetup, outcome: LoopOutcome, log, metadata, replicate: Replicate
) -> SimulationResult:
    """The :class:`SimulationResult` of the first ``outcome.samples`` rows of ``log``."""
    done = int(outcome.samples)
    signals = {name: values[:done] for name, values in log.signals._asdict().items()}
    controller = replicate.controller
    metadata = {**metadata, **replicate.columns()}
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
        theta_true=true_parameters(
            replicate.plant.payload.theta_after,
            replicate.plant.friction,
            controller.params.theta_nominal.size,
        ),
        theta_true_series=true_parameter_series(
            replicate.plant.payload,
            replicate.plant.friction,
            controller.params.theta_nominal.size,
            done,
        ),
        theta_nominal=controller.params.theta_nominal.copy(),
        control_rate=setup.settings.control_rate,
        metadata=metadata,
        **signals,
    )
