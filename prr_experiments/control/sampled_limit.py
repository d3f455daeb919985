"""The sampled-data stability limit of the adaptive laws under the zero-order hold (issue 16).

Single leg, rigid, small error (derivation: ``docs/controllers.md``, "The sampled-data limit"):
a slider of reflected mass ``m`` under a force held over each period ``T``,
``F_k = -K_v e_dot_k - K_p e_k``, with the velocity gain ``K_v`` and the position gain ``K_p``
of the printed law (``K_v = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C``,
``K_p = K_r Lambda + K_e``) plus the model term's ``-m Lambda e_dot`` (from
``Y theta_hat``: ``H u_dot`` with ``u_dot = q_d_ddot - Lambda e_dot - ...``). The exact
discretization of ``m e_ddot = F`` has the characteristic polynomial

    z^2 - (2 - a - b/2) z + (1 - a + b/2),    a = (K_v / m + Lambda) T,  b = K_p T^2 / m,

whose roots are inside the unit circle (Jury) iff ``a < 2`` and ``b < 2 a``. The first is the
limit that bites: past it a pole leaves through ``z = -1``, an oscillation at the Nyquist
frequency that grows by a factor ``|z|`` per sample. The second (``K_p T < 2 (K_v + m Lambda)``)
is where the hold's delay cancels the damping of the position loop; past it the growth is slow.
The same two conditions hold with the velocity from a backward difference of the measured
positions (the cubic of that loop has its limit at ``a = 2`` too), not with a low-passed one.

Plain arithmetic on floats (no numba), so that the tuner's search space can use it.
"""

from __future__ import annotations

from prr_experiments.control.gains import printed_feedback_gains

#: The fraction of the limit ``prr-tune`` lets the gains use (the linearization is about a
#: small error, and near the limit the Nyquist mode is barely damped).
TUNING_MARGIN = 0.9


def velocity_gain(K_r: float, K_e: float, Gamma: float, Lambda: float, K_C: float) -> float:
    """The ``e_dot`` gain of the printed A-S law, ``K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma
    K_C`` (N s/m; :func:`~prr_experiments.control.gains.printed_feedback_gains`); ``K_r`` for
    plain adaptive control (``Gamma = 0``)."""
    return printed_feedback_gains(K_r, K_e, Gamma, Lambda, K_C).velocity


def zoh_ratios(
    velocity_gain: float, position_gain: float, Lambda: float, period: float, mass: float
) -> tuple[float, float]:
    """How close the gains are to the two sampled-data limits (stable iff both are < 1).

    Parameters
    ----------
    velocity_gain : float
        ``K_v`` (N s/m), :func:`velocity_gain`.
    position_gain : float
        ``K_p = K_r Lambda + K_e`` (N/m).
    Lambda : float
        ``Lambda`` (1/s): the model term adds ``m Lambda`` to the velocity gain.
    period : float
        The control period ``T`` (s).
    mass : float
        The reflected mass of the lightest joint-space mode ``m`` (kg):
        :func:`lightest_joint_mass`.

    Returns
    -------
    (float, float)
        ``a / 2 = (K_v / m + Lambda) T / 2`` and ``b / (2 a) = K_p T / (2 (K_v + m Lambda))``.
    """
    damping = velocity_gain + mass * Lambda
    return damping * period / (2.0 * mass), position_gain * period / (2.0 * damping)


def gamma_limit(
    K_r: float, K_e: float, Lambda: float, K_C: float, period: float, mass: float, fraction=1.0
) -> float:
    """The ``Gamma`` (s) at which the velocity ratio of :func:`zoh_ratios` reaches ``fraction``
    with the other gains given (``K_v`` is affine in ``Gamma``); negative when ``K_r`` and
    ``Lambda`` alone are past it."""
    budget = 2.0 * fraction * mass / period - mass * Lambda - K_r
    return budget / (K_r + (K_r * Lambda + K_e) * K_C)


def lightest_joint_mass(robot, references) -> float:
    """The smallest eigenvalue of the joint-space inertia ``H(q)`` over the reference's poses
    (kg): the mass of the mode the sampled-data limit is reached on first (with equal gains on
    the legs). ``references`` is (n, >= 3), ``X_d`` first."""
    import numpy as np

    smallest = np.inf
    for pose in np.asarray(references, dtype=float)[:, :3]:
        inertia = robot.joint_inertia(robot.inverse_kinematics(pose), guess=pose)
        smallest = min(smallest, float(np.linalg.eigvalsh(inertia)[0]))
    return smallest
