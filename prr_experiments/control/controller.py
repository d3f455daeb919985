"""The friendly controller object: :class:`Controller`, one interface for every law.

A :class:`Controller` is immutable: it holds its model of the robot (geometry and *nominal*
parameters: it never sees the plant's true ones) and its settings, as compiled
:class:`~prr_experiments.control.records.ControllerParams`. What changes during a run lives in
a :class:`~prr_experiments.control.records.ControllerState` that each run gets fresh from
:meth:`Controller.initial_state` (the System/Context split of Drake), so one controller object
can run any number of times, in any order, with the same results. The same object could drive
a real robot's loop: nothing in it refers to the simulator.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from prr_experiments.control.estimator_settings import EstimatorSettings
from prr_experiments.control.records import (
    ControllerParams,
    ControllerState,
    ControllerWork,
    ControlSignals,
    ControlStatus,
    EstimatorState,
    EstimatorWork,
    ReferenceSample,
    new_signals,
)
from prr_experiments.control.step import controller_step
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.dynamics import new_state_terms
from prr_experiments.robot.geometry import N_PARAMETERS

CONTROL_STATUS_TEXT = {
    ControlStatus.OK: "ok",
    ControlStatus.FK_FAILED: "the controller's forward kinematics did not converge",
    ControlStatus.REFERENCE_UNREACHABLE: "the reference pose is unreachable",
    ControlStatus.SINGULAR: "J_P is singular at the controller's pose estimate",
}


def _estimator_memory(params: ControllerParams) -> EstimatorState:
    """``theta_hat`` nominal, ``P = P(0)`` and the filters at rest."""
    estimator = params.estimator
    count = params.theta_nominal.shape[0]
    return EstimatorState(
        theta_hat=params.theta_nominal.copy(),
        adaptation_gain=np.diag(estimator.initial_gain * estimator.estimated),
        # 1/sqrt(6) on every entry: a unit vector on the six of Table 1, and the power
        # iteration normalizes it anyway.
        norm_vector=np.full(count, 1.0 / math.sqrt(N_PARAMETERS)),
        filtered_momentum=np.zeros((3, count)),
        filtered_coriolis=np.zeros((3, count)),
        filtered_friction=np.zeros((3, count)),
        previous_momentum=np.zeros((3, count)),
        previous_coriolis=np.zeros((3, count)),
        previous_friction=np.zeros((3, count)),
        filtered_force=np.zeros(3),
    )


def _work(count: int) -> ControllerWork:
    return ControllerWork(
        desired_terms=new_state_terms(),
        measured_terms=new_state_terms(),
        regressor=np.zeros((3, count)),
        estimator=EstimatorWork(
            momentum=np.zeros((3, count)),
            coriolis=np.zeros((3, count)),
            friction=np.zeros((3, count)),
            prediction=np.zeros((3, count)),
            gain_regressor=np.zeros((count, 3)),
            correction=np.zeros((count, count)),
        ),
    )


@dataclass(frozen=True)
class Controller:
    """A sampled-data controller of the P-R-R robot, immutable.

    ``kind`` names it in outputs (``"pd"``, ``"as"``, ``"adaptive"``, ``"adaptive_matched"``,
    ...); ``params.law`` is its law's record. Build one with a law's factory
    (:func:`~prr_experiments.control.pd_controller`,
    :func:`~prr_experiments.control.as_controller`, ...). A run starts with
    ``state = controller.initial_state(home_pose)``; each sample calls
    ``controller.step(state, reference, q, q_dot)``, which updates ``state`` and returns that
    sample's :class:`~prr_experiments.control.records.ControlSignals` (``.torque``: the motor
    torques (N*m) to hold until the next sample).
    """

    kind: str
    model: PRRRobot
    params: ControllerParams
    estimator: EstimatorSettings | None = None

    @property
    def control_period(self) -> float:
        return float(self.params.period)

    @property
    def is_oracle(self) -> bool:
        return self.estimator is not None and self.estimator.is_oracle

    def initial_state(self, home_pose) -> ControllerState:
        """A fresh state: the law's memory at rest, ``theta_hat`` nominal, ``P = P(0)``, filters
        at rest, and the forward kinematics warm start at ``home_pose`` (a real controller knows
        its homing pose)."""
        count = self.params.theta_nominal.shape[0]
        return ControllerState(
            samples=np.zeros(1, dtype=np.int64),
            pose_estimate=np.array(home_pose, dtype=float).reshape(3),
            applied_force=np.zeros(3),
            law=self.params.law.new_memory(),
            estimator=_estimator_memory(self.params),
            work=_work(count),
        )

    def step(self, state: ControllerState, reference, q, q_dot) -> ControlSignals:
        """One sample: updates ``state`` and returns this sample's signals.

        Parameters
        ----------
        state : ControllerState
            From :meth:`initial_state`, carried from sample to sample.
        reference : array_like, shape (9,)
            ``X_d, X_d_dot, X_d_ddot`` at this sample (m, rad and their rates).
        q, q_dot : array_like, shape (3,)
            Measured slider positions (m) and velocities (m/s).

        Raises
        ------
        RuntimeError
            The step could not be computed (forward kinematics failed, singular ``J_P``,
            unreachable reference).
        """
        reference = np.asarray(reference, dtype=float)
        sample = ReferenceSample(
            np.ascontiguousarray(reference[0:3]),
            np.ascontiguousarray(reference[3:6]),
            np.ascontiguousarray(reference[6:9]),
        )
        signals = new_signals()
        status = controller_step(
            self.params,
            state,
            sample,
            np.ascontiguousarray(q, dtype=float),
            np.ascontiguousarray(q_dot, dtype=float),
            signals,
        )
        if status != ControlStatus.OK:
            raise RuntimeError(f"controller step failed: {CONTROL_STATUS_TEXT[status]}")
        return signals
