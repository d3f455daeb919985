"""One sample of any controller, compiled: :func:`controller_step`.

It reads only the reference sample, the measured ``q`` and ``q_dot``, and the controller's own
:class:`~prr_experiments.control.records.ControllerParams` and
:class:`~prr_experiments.control.records.ControllerState`. It has no access to the plant: where
it needs the pose it solves its own forward kinematics on the measured ``q``. What differs
between laws is one call, the law's feedback, which numba inlines into the step it compiles
for that law (:mod:`prr_experiments.control.registry`); the rest (the reference in joint
space, the pose estimate, the errors, the saturation, the estimator) is every law's.

:func:`controller_step` is resolved at compile time, so it is callable from compiled code
only; :func:`step_once` calls it from Python (``Controller.step``).
"""

from __future__ import annotations

import numpy as np
from numba.extending import overload

from prr_experiments._jit import JIT_OPTIONS, jit
from prr_experiments.control.estimation import update_estimate
from prr_experiments.control.motion import desired_joint_motion, estimate_pose
from prr_experiments.control.records import ControlStatus, EstimatorMode, JointMotion
from prr_experiments.control.registry import feedback_of


@jit(inline=True)
def saturate(params, force, signals):
    """Clip the motor torques to ``params.torque_limit`` and write the applied torques and
    slider forces into ``signals``."""
    ratio = params.transmission_ratio
    for leg in range(3):
        limit = params.torque_limit[leg]
        torque = min(max(force[leg] / ratio, -limit), limit)
        signals.torque[leg] = torque
        signals.force[leg] = torque * ratio


def controller_step(params, state, reference, q, q_dot, signals):
    """One sample of the controller: measurements in, motor torques out.

    Parameters
    ----------
    params : ControllerParams
        The controller's settings and model (read only).
    state : ControllerState
        What it keeps between samples; updated in place.
    reference : ReferenceSample
        ``X_d, X_d_dot, X_d_ddot`` at this sample.
    q, q_dot : ndarray, shape (3,)
        Measured slider positions (m) and velocities (m/s).
    signals : ControlSignals
        Written: this sample's torques (after saturation) and diagnostic signals.

    Returns
    -------
    ControlStatus
        ``OK`` or the reason the step could not be computed (then ``signals`` is incomplete).
    """
    raise NotImplementedError("controller_step runs in compiled code; from Python: step_once")


@overload(controller_step, jit_options=JIT_OPTIONS)
def _controller_step(params, state, reference, q, q_dot, signals):
    # The law of this controller, inlined below (it is a jit(inline=True) function).
    feedback = feedback_of(params)

    def step(params, state, reference, q, q_dot, signals):
        work = state.work
        desired = work.desired_terms
        reachable, q_d_dot, q_d_ddot = desired_joint_motion(
            params.geometry, reference, desired, False
        )
        if not reachable:
            return ControlStatus.REFERENCE_UNREACHABLE
        measured = work.measured_terms
        jac = np.empty((3, 3))
        pose_status, pose_rate = estimate_pose(
            params.geometry, params.fk_tolerance, state.pose_estimate, q, q_dot, measured, jac
        )
        if pose_status != ControlStatus.OK:
            return pose_status

        q_d = desired.q
        # The sample's joint-space errors go straight into its signals (views of the run's log).
        tracking = signals.tracking_error
        rates = np.empty((2, 3))
        tracking_rate = rates[0]
        mapped = rates[1]
        rate = reference.rate
        for leg in range(3):
            signals.q_desired[leg] = q_d[leg]
            signals.q_dot_desired[leg] = q_d_dot[leg]
            tracking[leg] = q[leg] - q_d[leg]
            tracking_rate[leg] = q_dot[leg] - q_d_dot[leg]
            mapped[leg] = jac[leg, 0] * rate[0] + jac[leg, 1] * rate[1] + jac[leg, 2] * rate[2]
            signals.pose_estimate[leg] = state.pose_estimate[leg]
            signals.prediction_error[leg] = 0.0
        motion = JointMotion(
            q, q_dot, q_d_dot, q_d_ddot, tracking, tracking_rate, mapped, pose_rate, jac,
            measured.jacobian_rate,
        )  # fmt: skip
        force = feedback(params, state, reference, motion, signals)
        saturate(params, force, signals)
        if params.estimator.mode != EstimatorMode.NONE:
            prediction_error = update_estimate(
                params.estimator,
                params.period,
                state.samples[0] == 0,
                state.estimator,
                work.estimator,
                measured,
                pose_rate,
                work.regressor,
                signals.sliding_variable,
                state.applied_force,
            )
            for leg in range(3):
                signals.prediction_error[leg] = prediction_error[leg]
        for leg in range(3):
            state.applied_force[leg] = signals.force[leg]
        state.samples[0] += 1
        return ControlStatus.OK

    return step


@jit
def step_once(params, state, reference, q, q_dot, signals):
    """:func:`controller_step` called from Python (same arguments and result)."""
    return controller_step(params, state, reference, q, q_dot, signals)
