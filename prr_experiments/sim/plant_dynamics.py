"""The true plant, compiled: rigid-body dynamics with friction, external forces and actuator
response (SPEC 13; equations in docs/model.md, "Real-world effects").

The integration state is ``(X, X_dot, z)``, shape (9,), with ``z`` the LuGre bristle
deflection of each leg. Over one control period the motors follow a first-order response
from the force they had at the period's start toward the held target
(:func:`motor_force_into`, exact for a held command); the disturbance is held over the period.
Both integrators (fixed-step RK4 here, DOP853 in :mod:`prr_experiments.sim.stepped_plants`)
integrate the same right-hand side, :func:`rates_at_into`.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot.fused_dynamics import mass_and_bias_into
from prr_experiments.robot.kinematics import STATUS_GUIDE_SINGULAR, STATUS_OK, inverse3_into
from prr_experiments.sim.records import FrictionLaw, PlantWork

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
def new_plant_work():
    """Fresh :class:`~prr_experiments.sim.records.PlantWork` arrays."""
    return PlantWork(
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.empty((3, 3)),
        np.empty(3),
        np.empty(3),
        np.empty((5, STATE_SIZE)),
    )


@jit
def rates_at_into(plant, theta, state, start, target, offset, k, work, out):
    """``d/dt (X, X_dot, z)`` of the true plant ``offset`` seconds into the period from sample
    ``k``: the motors responding from ``start`` toward ``target`` (slider forces, N), friction,
    and the disturbance of period ``k``; ``M X_ddot = J_P^T F_net + w - N X_dot`` with
    ``F_net = F_motor - F_friction + F_disturbance`` on each slider and ``w`` the platform
    wrench. ``work`` (:func:`new_plant_work`) holds the intermediate arrays. Returns a
    kinematics status (``STATUS_OK`` on success)."""
    # Every record field is read once, up front, and the function has one return: numba
    # references each array it reads, and its LLVM pass removes those reference counts (an
    # atomic operation each) only when they are not interleaved with others along branches;
    # written this way a call costs 0.37 us instead of 0.50 (prr-bench).
    friction = plant.friction
    slider_force = plant.disturbance.slider_force
    wrench = plant.disturbance.platform_wrench
    lag = plant.actuator.lag_rate
    jac = work.jacobian
    mass = work.mass
    bias = work.bias
    rhs = work.rhs
    inverse = work.mass_inverse
    status = mass_and_bias_into(plant.geometry, theta, state, state[3:6], jac, mass, bias)
    if status == STATUS_OK:
        xd, yd, phid = state[3], state[4], state[5]
        decay = math.exp(-lag * offset) if lag > 0.0 else 0.0
        rhs[0] = wrench[k, 0] - bias[0]
        rhs[1] = wrench[k, 1] - bias[1]
        rhs[2] = wrench[k, 2] - bias[2]
        for leg in range(3):
            v = jac[leg, 0] * xd + jac[leg, 1] * yd + jac[leg, 2] * phid
            friction_force, bristle_rate = leg_friction(friction, leg, v, state[6 + leg])
            out[6 + leg] = bristle_rate
            motor = target[leg] if lag <= 0.0 else target[leg] + (start[leg] - target[leg]) * decay
            net = motor - friction_force + slider_force[k, leg]
            rhs[0] += jac[leg, 0] * net
            rhs[1] += jac[leg, 1] * net
            rhs[2] += jac[leg, 2] * net
        if inverse3_into(mass, inverse) == 0.0:
            status = STATUS_GUIDE_SINGULAR
        else:
            for r in range(3):
                out[3 + r] = (
                    inverse[r, 0] * rhs[0] + inverse[r, 1] * rhs[1] + inverse[r, 2] * rhs[2]
                )
            out[0] = xd
            out[1] = yd
            out[2] = phid
    return status


@jit
def rk4_period_into(plant, theta, k, start, target, state, period, substeps, work):
    """Advance ``state`` (9,) over the period from sample ``k`` by ``substeps`` fixed RK4
    steps, the motors responding from ``start`` toward ``target`` (slider forces, N).

    Returns ``STATUS_OK`` or the kinematics status of a stage that left the reachable set.
    """
    # One return and no stage views held across branches, for the reason given in
    # rates_at_into: stages[0..3] are the slopes k1..k4, stages[4] the stage state.
    h = period / substeps
    stages = work.stages
    status = STATUS_OK
    step = 0
    while status == STATUS_OK and step < substeps:
        t0 = step * h
        status = rates_at_into(plant, theta, state, start, target, t0, k, work, stages[0])
        if status == STATUS_OK:
            for j in range(STATE_SIZE):
                stages[4, j] = state[j] + 0.5 * h * stages[0, j]
            status = rates_at_into(
                plant, theta, stages[4], start, target, t0 + 0.5 * h, k, work, stages[1]
            )
        if status == STATUS_OK:
            for j in range(STATE_SIZE):
                stages[4, j] = state[j] + 0.5 * h * stages[1, j]
            status = rates_at_into(
                plant, theta, stages[4], start, target, t0 + 0.5 * h, k, work, stages[2]
            )
        if status == STATUS_OK:
            for j in range(STATE_SIZE):
                stages[4, j] = state[j] + h * stages[2, j]
            status = rates_at_into(
                plant, theta, stages[4], start, target, t0 + h, k, work, stages[3]
            )
        if status == STATUS_OK:
            for j in range(STATE_SIZE):
                state[j] += (
                    h
                    / 6.0
                    * (stages[0, j] + 2.0 * stages[1, j] + 2.0 * stages[2, j] + stages[3, j])
                )
        step += 1
    return status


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
