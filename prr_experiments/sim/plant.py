"""The true plant, compiled: rigid-body dynamics with friction, external forces and actuator
response (SPEC 13; equations in docs/model.md, "Real-world effects").

The integration state is ``(X, X_dot, z)``, shape (9,), with ``z`` the LuGre bristle
deflection of each leg. Over one control period the motors follow a first-order response
from the force they had at the period's start toward the held target
(:func:`motor_force_into`, exact for a held command); the disturbance is held over the period.
Both integrators (fixed-step RK4 here, DOP853 in :mod:`prr_experiments.sim.plants`) integrate
the same right-hand side, :func:`plant_rates_into`.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot.dynamics import (
    joint_rate_into,
    net_platform_acceleration_into,
    state_terms_into,
)
from prr_experiments.robot.kinematics import STATUS_GUIDE_SINGULAR, STATUS_OK
from prr_experiments.sim.records import FrictionLaw

#: Size of the plant's integration state (X, X_dot, z).
STATE_SIZE = 9
#: sqrt(2 e), the peak of Simscape's Stribeck term ``sqrt(2e) exp(-u^2) u`` is 1 at u = 1/sqrt(2).
STRIBECK_SCALE = math.sqrt(2.0 * math.e)


@jit(inline=True)
def friction_into(friction, velocity, bristle, force_out, bristle_rate_out):
    """Friction force on each slider (opposing ``velocity``, N) and the bristle rate.

    Parameters
    ----------
    friction : FrictionModel
    velocity : ndarray, shape (3,)
        Slider velocities (m/s).
    bristle : ndarray, shape (3,)
        LuGre bristle deflections ``z`` (m); ignored by the other laws.
    force_out, bristle_rate_out : ndarray, shape (3,)
        Written: the friction force ``F_f`` (the slider feels ``-F_f``) and ``z_dot``.
    """
    law = friction.law
    for leg in range(3):
        v = velocity[leg]
        viscous = friction.viscous[leg] * v
        bristle_rate_out[leg] = 0.0
        if law == FrictionLaw.VISCOUS:
            force_out[leg] = viscous
        elif law == FrictionLaw.COULOMB:
            coulomb = friction.coulomb[leg]
            force_out[leg] = coulomb * math.tanh(v / friction.coulomb_velocity[leg]) + viscous
        elif law == FrictionLaw.STRIBECK:
            coulomb = friction.coulomb[leg]
            breakaway = friction.stribeck_velocity[leg]
            u = v / (breakaway * math.sqrt(2.0))
            stribeck = STRIBECK_SCALE * (friction.static[leg] - coulomb) * math.exp(-u * u) * u
            force_out[leg] = stribeck + coulomb * math.tanh(v / (breakaway / 10.0)) + viscous
        else:
            coulomb = friction.coulomb[leg]
            ratio = v / friction.stribeck_velocity[leg]
            steady = coulomb + (friction.static[leg] - coulomb) * math.exp(-ratio * ratio)
            stiffness = friction.bristle_stiffness[leg]
            rate = v - stiffness * abs(v) * bristle[leg] / steady
            bristle_rate_out[leg] = rate
            force_out[leg] = (
                stiffness * bristle[leg] + friction.bristle_damping[leg] * rate + viscous
            )


@jit(inline=True)
def motor_force_into(actuator, start, target, offset, out):
    """Motor force on each slider ``offset`` seconds into a period (N): the first-order
    response ``target + (start - target) exp(-offset / T_a)``, or ``target`` without lag."""
    if actuator.lag_rate <= 0.0:
        for leg in range(3):
            out[leg] = target[leg]
        return
    decay = math.exp(-actuator.lag_rate * offset)
    for leg in range(3):
        out[leg] = target[leg] + (start[leg] - target[leg]) * decay


@jit(inline=True)
def plant_rates_into(plant, theta, state, motor_force, k, terms, scratch, out):
    """``d/dt (X, X_dot, z)`` of the true plant with ``motor_force`` (3,) on the sliders and
    the disturbance of period ``k``. Returns a kinematics status (``STATUS_OK`` on success)."""
    pose = state[0:3]
    pose_rate = state[3:6]
    status, _, _ = state_terms_into(plant.geometry, pose, pose_rate, terms)
    if status != STATUS_OK:
        return status
    velocity = np.empty(3)
    joint_rate_into(terms, pose_rate, velocity)
    friction = np.empty(3)
    friction_into(plant.friction, velocity, state[6:9], friction, out[6:9])
    net = np.empty(3)
    disturbance = plant.disturbance.slider_force[k]
    for leg in range(3):
        net[leg] = motor_force[leg] - friction[leg] + disturbance[leg]
    wrench = plant.disturbance.platform_wrench[k]
    if not net_platform_acceleration_into(terms, theta, pose_rate, net, wrench, out[3:6], scratch):
        return STATUS_GUIDE_SINGULAR
    out[0] = pose_rate[0]
    out[1] = pose_rate[1]
    out[2] = pose_rate[2]
    return STATUS_OK


@jit(inline=True)
def rates_at_into(plant, theta, state, start, target, offset, k, terms, scratch, out):
    """:func:`plant_rates_into` ``offset`` seconds into the period from sample ``k``, the
    motors responding from ``start`` toward ``target``."""
    force = np.empty(3)
    motor_force_into(plant.actuator, start, target, offset, force)
    return plant_rates_into(plant, theta, state, force, k, terms, scratch, out)


@jit
def rk4_period_into(plant, theta, k, start, target, state, period, substeps, terms):
    """Advance ``state`` (9,) over the period from sample ``k`` by fixed-step RK4, the motors
    responding from ``start`` toward ``target`` (slider forces, N).

    Returns ``STATUS_OK`` or the kinematics status of a stage that left the reachable set.
    """
    h = period / substeps
    scratch = np.empty((4, 3, 3))
    k1 = np.empty(STATE_SIZE)
    k2 = np.empty(STATE_SIZE)
    k3 = np.empty(STATE_SIZE)
    k4 = np.empty(STATE_SIZE)
    stage = np.empty(STATE_SIZE)
    for step in range(substeps):
        t0 = step * h
        status = rates_at_into(plant, theta, state, start, target, t0, k, terms, scratch, k1)
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + 0.5 * h * k1[j]
        status = rates_at_into(
            plant, theta, stage, start, target, t0 + 0.5 * h, k, terms, scratch, k2
        )
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + 0.5 * h * k2[j]
        status = rates_at_into(
            plant, theta, stage, start, target, t0 + 0.5 * h, k, terms, scratch, k3
        )
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + h * k3[j]
        status = rates_at_into(plant, theta, stage, start, target, t0 + h, k, terms, scratch, k4)
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            state[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return STATUS_OK


@jit
def command_motors(actuator, log, k, motor, target):
    """At sample ``k``, after the controller: the motors' target force into ``target`` and,
    without lag, ``motor`` (their force now) set to it; logs the applied force."""
    motor_target_into(actuator, log.signals.torque, k, target)
    if actuator.lag_rate <= 0.0:
        for leg in range(3):
            motor[leg] = target[leg]
    for leg in range(3):
        log.applied_force[k, leg] = motor[leg]


@jit(inline=True)
def motor_target_into(actuator, commanded_torque, k, out):
    """The slider force the motors head for over the period from sample ``k``: the torque
    commanded ``delay_samples`` periods before (zero before the first), times each motor's
    ``1 + torque-constant error``, plus the torque noise, times ``2 pi / l``.

    ``commanded_torque`` is the (n, 3) log of the controller's saturated torques.
    """
    source = k - actuator.delay_samples
    for leg in range(3):
        command = commanded_torque[source, leg] if source >= 0 else 0.0
        torque = actuator.gain[leg] * command + actuator.torque_noise[k, leg]
        out[leg] = actuator.transmission_ratio * torque
