"""The sampled-data stability of any linear feedback law under the zero-order hold, computed
numerically from the loop's one-period map (SPEC 15, "Stability"; ``docs/controllers.md``,
"The sampled-data limit").

At an operating point (:class:`~.linear_feedback.OperatingPoint`) the plant is rigid with
small errors, ``H e_ddot = F`` (``H`` the plant's joint-space inertia there), and the force
``F_k`` the controller computes from its measurement at sample ``k`` is held over the period
``T``. The exact discretization of that double integrator (the matrix exponential of the
augmented system, which is a polynomial here) is

    e_{k+1} = e_k + T e_dot_k + (T^2 / 2) H^-1 F_k,      e_dot_{k+1} = e_dot_k + T H^-1 F_k.

With the law's ``F_k = -K z_k``, ``z = (e, e_dot, x)`` (:mod:`.linear_feedback`; ``x`` its own
states) and its states' update, the loop is ``z_{k+1} = Phi z_k``: stable at the point iff the
spectral radius of ``Phi`` is below 1, and the law's limit is its worst point.

Scaling the feedback ``K`` by ``s`` (not the law's own state dynamics) makes
``Phi(s) = Phi_0 - s Gamma K``. Its stable scales are an interval whose upper end, the limit
that tuning runs into, is where a pole leaves through ``z = -1`` (an oscillation at the
Nyquist frequency): ``det(I + Phi(s)) = 0``, so ``1 / s`` is an eigenvalue of the 3 x 3
matrix ``K (I + Phi_0)^-1 Gamma`` (:func:`nyquist_ratio`). For the rigid plant and a law
without states (or with an integral of ``e``) that crossing does not depend on the position
gains at all (``det(I + Phi) = 2^3 det(2 I - T H^-1 K_v)`` times ``2^n``, ``K_v`` the velocity
part of ``K``): for one leg it is the velocity ratio ``a / 2`` of
:func:`~.sampled_limit.zoh_ratios`. The lower end of the interval (where there is one) is
the slow limit (the hold's delay against the position loop's damping, a too strong integral):
more gain, not less, cures it. A law whose force holds states can instead lose a complex
pair of poles before any reaches ``z = -1`` (random lagged laws; contouring's partner, rarely):
:func:`limit_scale` finds the upper end in every case, by bisection on the spectral radius
where the Nyquist scale is not it. The Lyapunov variant's integral adds a second limit that
holds at every scale, ``Gamma K_C G_p T / 2 < K_r + m Lambda`` with
``G_p = K_r Lambda / (1 + Gamma K_C) + K_e`` (past it the Nyquist matrix
has no positive eigenvalue and the loop is unstable at any scale): like the printed law's
second condition it is no upper end, and the tuner does not cap it.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from typing import NamedTuple

import numpy as np
from scipy.linalg import null_space

# Register the linearizations: PD and the A-S family, and the synchronization family's laws.
import prr_experiments.control.linearized_laws  # noqa: F401
import prr_experiments.control.linearized_sync_laws  # noqa: F401
from prr_experiments.control.linear_feedback import LinearFeedback, OperatingPoint, linearize
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.geometry import N_PARAMETERS

#: Bisections in log space stop at this width (relative, far below any gain's resolution).
BISECTION_TOLERANCE = 1e-13
#: Singular values below this (relative, rows normalized) are zero in finding the modes the
#: feedback cannot move (:func:`feedback_loop`).
RANK_TOLERANCE = 1e-10
#: :func:`limit_scale` takes the Nyquist scale as the upper end of the stable scales when the
#: loop is stable this fraction below it.
JUST_BELOW = 1e-6
#: :func:`limit_scale` looks for a stable scale below an unstable one in steps of this factor,
#: down to :data:`DOWN_STEPS` steps (a ten-thousandth: further down every pole is so close to 1
#: that rounding decides, and a loop stable only there is stable at no gain worth tuning), and
#: for an unstable one above a stable one up to :data:`UP_STEPS` steps.
SEARCH_FACTOR = 10.0
DOWN_STEPS = 4
UP_STEPS = 15
#: An eigenvalue of the Nyquist matrix with a relative imaginary part below this is real.
REAL_TOLERANCE = 1e-9


def plant_step(inertia: np.ndarray, period: float) -> tuple[np.ndarray, np.ndarray]:
    """The rigid plant's exact one-period map under a held force.

    Parameters
    ----------
    inertia : ndarray, shape (3, 3)
        ``H`` (kg).
    period : float
        ``T`` (s).

    Returns
    -------
    (ndarray, ndarray)
        ``transition`` (6, 6) and ``hold`` (6, 3) with
        ``(e, e_dot)_{k+1} = transition (e, e_dot)_k + hold F_k``.
    """
    inverse = np.linalg.inv(inertia)
    transition = np.eye(6)
    transition[:3, 3:] = period * np.eye(3)
    hold = np.vstack((0.5 * period**2 * inverse, period * inverse))
    return transition, hold


def _open_loop(point: OperatingPoint, feedback: LinearFeedback):
    """``Phi_0`` (6 + n, 6 + n), ``Gamma`` (6 + n, 3) and ``K`` (3, 6 + n) of the loop."""
    transition, hold = plant_step(point.inertia, point.period)
    states = feedback.states
    count = states.count
    open_loop = np.zeros((6 + count, 6 + count))
    open_loop[:6, :6] = transition
    open_loop[6:, :3] = states.from_error
    open_loop[6:, 3:6] = states.from_rate
    open_loop[6:, 6:] = states.transition
    gamma = np.vstack((hold, np.zeros((count, 3))))
    return open_loop, gamma, feedback.force_matrix(point.model_inertia)


def one_period_map(
    point: OperatingPoint, feedback: LinearFeedback, scale: float = 1.0
) -> np.ndarray:
    """``Phi`` (6 + n, 6 + n): ``(e, e_dot, x)_{k+1} = Phi (e, e_dot, x)_k``, with the law's
    feedback scaled by ``scale``."""
    open_loop, gamma, force = _open_loop(point, feedback)
    return open_loop - scale * gamma @ force


class FeedbackLoop(NamedTuple):
    """The loop's one-period map on the modes its feedback moves: ``Phi(s) = open_loop -
    s hold @ force`` (:func:`feedback_loop`)."""

    open_loop: np.ndarray
    hold: np.ndarray
    force: np.ndarray

    def radius(self, scale: float = 1.0) -> float:
        """The spectral radius with the feedback scaled by ``scale``."""
        matrix = self.open_loop - scale * self.hold @ self.force
        return float(np.max(np.abs(np.linalg.eigvals(matrix)), initial=0.0))


def _null_space(matrix: np.ndarray) -> np.ndarray:
    """An orthonormal basis (columns) of the null space of ``matrix`` with its rows
    normalized (so that a stiff gain's row and a period's row weigh alike)."""
    norms = np.linalg.norm(matrix, axis=1, keepdims=True)
    return null_space(matrix / np.where(norms > 0.0, norms, 1.0), rcond=RANK_TOLERANCE)


def _deflated(loop: FeedbackLoop, modes: np.ndarray) -> FeedbackLoop:
    """``loop`` on the orthogonal complement of ``modes`` (columns), right or left
    eigenvectors of eigenvalue 1 at every scale."""
    if modes.shape[1] == 0:
        return loop
    # Q spans the complement: Phi V = V (right) or W^T Phi = W^T (left) makes Phi block
    # triangular in the basis (V, Q) or (Q, W), with Q^T Phi Q the block of the other modes.
    basis = null_space(modes.T)
    return FeedbackLoop(basis.T @ loop.open_loop @ basis, basis.T @ loop.hold, loop.force @ basis)


def feedback_loop(point: OperatingPoint, feedback: LinearFeedback) -> FeedbackLoop:
    """The loop of ``feedback`` at ``point`` without its eigenvalues 1 that no feedback scale
    moves: the law's own equilibria that its force does not see (right eigenvectors with
    ``(Phi_0 - I) v = 0``, ``K v = 0``: the Lyapunov variant's ``e* = 0`` set) and the modes
    its force cannot reach (left, ``w^T (Phi_0 - I) = 0``, ``w^T Gamma = 0``: the common mode
    of an integral of ``L e``). They are no limit of the gains, and rounding would put them
    either side of the unit circle."""
    open_loop, hold, force = _open_loop(point, feedback)
    loop = FeedbackLoop(open_loop, hold, force)
    identity = np.eye(open_loop.shape[0])
    loop = _deflated(loop, _null_space(np.vstack((open_loop - identity, force))))
    identity = np.eye(loop.open_loop.shape[0])
    unreachable = _null_space(np.hstack((loop.open_loop - identity, loop.hold)).T)
    return _deflated(loop, unreachable)


def spectral_radius(point: OperatingPoint, feedback: LinearFeedback, scale: float = 1.0) -> float:
    """The largest ``|z|`` of :func:`one_period_map` over the modes the feedback moves
    (:func:`feedback_loop`): stable iff < 1."""
    return feedback_loop(point, feedback).radius(scale)


def is_stable(point: OperatingPoint, feedback: LinearFeedback, scale: float = 1.0) -> bool:
    """Whether the loop at ``point`` with the feedback scaled by ``scale`` is stable (its
    :func:`spectral_radius` below 1)."""
    return spectral_radius(point, feedback, scale) < 1.0


def nyquist_ratio(point: OperatingPoint, feedback: LinearFeedback) -> float:
    """``1 / s`` of the smallest feedback scale ``s`` at which a pole reaches ``z = -1``: the
    loop is within its upper limit iff this is below 1, and within a fraction ``m`` of it iff
    it is at most ``m`` (0 if no scale reaches it, inf if the open loop is there already).

    ``1 / s`` is an eigenvalue of ``K (I + Phi_0)^-1 Gamma``, and ``(I + Phi_0)^-1 Gamma`` is
    ``(0, (T / 2) H^-1)`` on ``(e, e_dot)`` and ``-(I + T_x)^-1 B_v (T / 2) H^-1`` on the
    states, so the matrix is ``(K_v - K_x (I + T_x)^-1 B_v) (T / 2) H^-1``: only the velocity
    feedback and the states the velocity drives count. For one leg of mass ``m`` without
    states it is the velocity ratio ``(K_v / m + Lambda) T / 2``.
    """
    model = point.model_inertia
    velocity = feedback.velocity + model @ feedback.model_velocity
    states = feedback.states
    if states.count:
        try:
            driven = np.linalg.solve(np.eye(states.count) + states.transition, states.from_rate)
        except np.linalg.LinAlgError:
            return math.inf
        velocity = velocity - (states.force_gain + model @ states.model_gain) @ driven
    # The eigenvalues of V (T / 2) H^-1 are those of (T / 2) H^-1 V.
    values = np.linalg.eigvals((0.5 * point.period) * np.linalg.solve(point.inertia, velocity))
    real = values.real[np.abs(values.imag) <= REAL_TOLERANCE * np.abs(values)]
    return float(real.max(initial=0.0))


def limit_scale(point: OperatingPoint, feedback: LinearFeedback) -> float:
    """The upper end of the loop's stable feedback scales at ``point``: the law is within its
    sampled-data limit there iff this is above 1, and within a fraction ``m`` of it iff it is
    at least ``1 / m``.

    The Nyquist scale (:func:`nyquist_ratio`, closed form) when the loop is stable just below
    it (:data:`JUST_BELOW`): the case of every law without a lagged force (one eigenvalue
    problem more). Otherwise the first unstable scale above the largest stable one found in
    steps of :data:`SEARCH_FACTOR` below the Nyquist scale (or, without one, around 1), by
    bisection on the spectral radius. Where no scale is stable (a slow limit at every scale,
    which more gain does not cure) it is the Nyquist scale, which bounds the gains all the
    same; inf where no scale is unstable.
    """
    ratio = nyquist_ratio(point, feedback)
    nyquist = math.inf if ratio == 0.0 else 1.0 / ratio
    # The whole loop first: the modes no scale moves are eigenvalues 1 that rounding may put
    # a little outside; only then is the loop without them (two null spaces) worth its cost.
    if math.isfinite(nyquist):
        unstable = nyquist * (1.0 - JUST_BELOW)
        if FeedbackLoop(*_open_loop(point, feedback)).radius(unstable) < 1.0:
            return nyquist
    loop = feedback_loop(point, feedback)

    def stable(scale: float) -> bool:
        return loop.radius(scale) < 1.0

    if math.isfinite(nyquist):
        if stable(unstable):
            return nyquist
    else:
        unstable = 1.0
        for _ in range(UP_STEPS):
            if not stable(unstable):
                break
            unstable *= SEARCH_FACTOR
        else:
            return math.inf
    for _ in range(DOWN_STEPS):
        below = unstable / SEARCH_FACTOR
        if stable(below):
            return _boundary(stable, below, unstable, "scale")
        unstable = below
    return nyquist


def limit_ratio(point: OperatingPoint, feedback: LinearFeedback) -> float:
    """``1 / limit_scale``: how close the law is to its sampled-data limit at ``point``
    (below 1 within it; 0 if no scale reaches it). For one leg of mass ``m`` it is the
    velocity ratio ``(K_v / m + Lambda) T / 2`` of
    :func:`~prr_experiments.control.sampled_limit.zoh_ratios`."""
    return 1.0 / limit_scale(point, feedback)


def operating_points(
    plant: PRRRobot,
    model: PRRRobot,
    references: np.ndarray,
    period: float,
    model_theta: np.ndarray | None = None,
) -> list[OperatingPoint]:
    """The operating points of a reference: at each pose, the joint position the controller
    drives the plant to (its own inverse kinematics), the plant's and the model's inertia
    there and the model's ``J_P``.

    Parameters
    ----------
    plant, model : PRRRobot
        The plant (its own parameters) and the controller's model.
    references : ndarray, shape (n, >= 6)
        ``X_d, X_d_dot`` per row (m, rad and their rates).
    period : float
        The control period ``T`` (s).
    model_theta : ndarray, shape (>= 6,), optional
        The controller's nominal parameters (default the model's own).
    """
    theta = None if model_theta is None else np.asarray(model_theta)[:N_PARAMETERS]
    points = []
    for row in np.asarray(references, dtype=float):
        pose, rate = row[:3].copy(), row[3:6].copy()
        q = model.inverse_kinematics(pose)
        points.append(
            OperatingPoint(
                float(period),
                pose,
                rate,
                model.jacobian(pose),
                plant.joint_inertia(q, guess=pose),
                model.joint_inertia(q, guess=pose, theta=theta),
            )
        )
    return points


def worst_spectral_radius(
    kind: str, settings: Mapping[str, object], points: Sequence[OperatingPoint]
) -> float:
    """The largest :func:`spectral_radius` of controller ``kind`` over ``points``: the loop is
    stable along the reference iff it is below 1."""
    return max(spectral_radius(p, linearize(kind, settings, p)) for p in points)


def worst_limit_ratio(
    kind: str, settings: Mapping[str, object], points: Sequence[OperatingPoint]
) -> float:
    """The largest :func:`limit_ratio` of controller ``kind`` over ``points``: the law is
    within its sampled-data limit along the reference iff it is below 1."""
    return max(limit_ratio(p, linearize(kind, settings, p)) for p in points)


def _boundary(stable: Callable[[float], bool], low: float, high: float, name: str) -> float:
    """The value between ``low`` (stable) and ``high`` (not) where ``stable`` changes, by
    bisection in log space."""
    if not (0.0 < low < high and stable(low) and not stable(high)):
        raise ValueError(
            f"{name} in [{low!r}, {high!r}] is not allowed: a positive range, stable at its "
            "low end and unstable at its high end"
        )
    below, above = math.log(low), math.log(high)
    while above - below > BISECTION_TOLERANCE:
        middle = 0.5 * (below + above)
        below, above = (middle, above) if stable(math.exp(middle)) else (below, middle)
    return math.exp(0.5 * (below + above))


def critical_gain(
    kind: str,
    settings: Mapping[str, object],
    gain: str,
    low: float,
    high: float,
    points: Sequence[OperatingPoint],
) -> float:
    """The value of ``gain`` (the others as in ``settings``) at which the worst spectral
    radius over ``points`` exceeds 1 (:func:`is_stable`), by bisection between ``low``
    (stable) and ``high``.

    Raises
    ------
    ValueError
        If the loop is not stable at ``low`` and unstable at ``high``.
    """

    def stable(value: float) -> bool:
        return worst_spectral_radius(kind, {**settings, gain: value}, points) < 1.0

    return _boundary(stable, low, high, gain)
