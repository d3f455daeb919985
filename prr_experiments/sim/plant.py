"""The true plant, compiled: rigid-body dynamics with friction, external forces and actuator
response (SPEC 13; equations in docs/model.md, "Real-world effects").

The integration state is ``(X, X_dot, z)``, shape (9,), with ``z`` the LuGre bristle
deflection of each leg. Over one control period the motors follow a first-order response
from the force they had at the period's start toward the held target
(:func:`motor_force_into`, exact for a held command); the disturbance is held over the period.
Both integrators (fixed-step RK4 here, DOP853 in :mod:`prr_experiments.sim.plants`) integrate
the same right-hand side, :func:`rates_at_into`.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot.dynamics import net_platform_acceleration_into, state_terms_into
from prr_experiments.robot.kinematics import STATUS_GUIDE_SINGULAR, STATUS_OK
from prr_experiments.sim.records import FrictionLaw

#: Size of the plant's integration state (X, X_dot, z).
STATE_SIZE = 9
#: sqrt(2 e), the peak of Simscape's Stribeck term ``sqrt(2e) exp(-u^2) u`` is 1 at u = 1/sqrt(2).
STRIBECK_SCALE = math.sqrt(2.0 * math.e)


@jit(inline=True)
def leg_friction(friction, leg, v, z):
    """Friction force on slider ``leg`` at velocity ``v`` (m/s) and bristle deflection ``z``
    (m; LuGre only): ``(F_f, z_dot)``, the slider feeling ``-F_f`` (N)."""
    law = friction.law
    viscous = friction.viscous[leg] * v
    if law == FrictionLaw.VISCOUS:
        return viscous, 0.0
    coulomb = friction.coulomb[leg]
    if law == FrictionLaw.COULOMB:
        return coulomb * math.tanh(v / friction.coulomb_velocity[leg]) + viscous, 0.0
    if law == FrictionLaw.STRIBECK:
        breakaway = friction.stribeck_velocity[leg]
        u = v / (breakaway * math.sqrt(2.0))
        stribeck = STRIBECK_SCALE * (friction.static[leg] - coulomb) * math.exp(-u * u) * u
        return stribeck + coulomb * math.tanh(v / (breakaway / 10.0)) + viscous, 0.0
    ratio = v / friction.stribeck_velocity[leg]
    steady = coulomb + (friction.static[leg] - coulomb) * math.exp(-ratio * ratio)
    stiffness = friction.bristle_stiffness[leg]
    rate = v - stiffness * abs(v) * z / steady
    return stiffness * z + friction.bristle_damping[leg] * rate + viscous, rate


@jit
def friction_into(friction, velocity, bristle, force_out, bristle_rate_out):
    """Friction force on each slider (N) and the bristle rate (m/s), each (3,), at slider
    velocities ``velocity`` and bristle deflections ``bristle`` (:func:`leg_friction`)."""
    for leg in range(3):
        force, rate = leg_friction(friction, leg, velocity[leg], bristle[leg])
        force_out[leg] = force
        bristle_rate_out[leg] = rate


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


@jit
def rates_at_into(plant, theta, state, start, target, offset, k, terms, scratch, net, out):
    """``d/dt (X, X_dot, z)`` of the true plant ``offset`` seconds into the period from sample
    ``k``: the motors responding from ``start`` toward ``target`` (slider forces, N), friction,
    and the disturbance of period ``k``. ``scratch`` (4, 3, 3) and ``net`` (3,) are work
    arrays (this runs at every RK4 stage, so it makes no array of its own). Returns a
    kinematics status (``STATUS_OK`` on success)."""
    pose_rate = state[3:6]
    status, _, _ = state_terms_into(plant.geometry, state[0:3], pose_rate, terms)
    if status != STATUS_OK:
        return status
    jac = terms.jacobian
    lag = plant.actuator.lag_rate
    decay = math.exp(-lag * offset) if lag > 0.0 else 0.0
    for leg in range(3):
        v = jac[leg, 0] * pose_rate[0] + jac[leg, 1] * pose_rate[1] + jac[leg, 2] * pose_rate[2]
        friction, bristle_rate = leg_friction(plant.friction, leg, v, state[6 + leg])
        out[6 + leg] = bristle_rate
        motor = target[leg] if lag <= 0.0 else target[leg] + (start[leg] - target[leg]) * decay
        net[leg] = motor - friction + plant.disturbance.slider_force[k, leg]
    if not net_platform_acceleration_into(
        terms, theta, pose_rate, net, plant.disturbance.platform_wrench[k], out[3:6], scratch
    ):
        return STATUS_GUIDE_SINGULAR
    out[0] = pose_rate[0]
    out[1] = pose_rate[1]
    out[2] = pose_rate[2]
    return STATUS_OK


@jit
def rk4_period_into(plant, theta, k, start, target, state, period, substeps, terms):
    """Advance ``state`` (9,) over the period from sample ``k`` by fixed-step RK4, the motors
    responding from ``start`` toward ``target`` (slider forces, N).

    Returns ``STATUS_OK`` or the kinematics status of a stage that left the reachable set.
    """
    h = period / substeps
    scratch = np.empty((4, 3, 3))
    net = np.empty(3)
    k1 = np.empty(STATE_SIZE)
    k2 = np.empty(STATE_SIZE)
    k3 = np.empty(STATE_SIZE)
    k4 = np.empty(STATE_SIZE)
    stage = np.empty(STATE_SIZE)
    for step in range(substeps):
        t0 = step * h
        status = rates_at_into(plant, theta, state, start, target, t0, k, terms, scratch, net, k1)
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + 0.5 * h * k1[j]
        status = rates_at_into(
            plant, theta, stage, start, target, t0 + 0.5 * h, k, terms, scratch, net, k2
        )
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + 0.5 * h * k2[j]
        status = rates_at_into(
            plant, theta, stage, start, target, t0 + 0.5 * h, k, terms, scratch, net, k3
        )
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            stage[j] = state[j] + h * k3[j]
        status = rates_at_into(
            plant, theta, stage, start, target, t0 + h, k, terms, scratch, net, k4
        )
        if status != STATUS_OK:
            return status
        for j in range(STATE_SIZE):
            state[j] += h / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j])
    return STATUS_OK


@jit
def command_motors(actuator, log, k, period, motor, target):
    """At sample ``k``, after the controller: ``motor`` (their slider force now, in place) and
    ``target`` (the force they head for over the coming period, written).

    ``motor`` and ``target`` carry over from sample ``k - 1``: with a lag the motors have
    spent that period responding toward the old target, so ``motor`` first becomes
    :func:`motor_force_into` at the period's end; without a lag it is the new target. The
    applied force is logged.
    """
    if k > 0 and actuator.lag_rate > 0.0:
        motor_force_into(actuator, motor, target, period, motor)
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
