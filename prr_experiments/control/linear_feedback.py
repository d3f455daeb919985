"""A control law's feedback on the leg errors, linearized: what a law tells the sampled-data
stability analysis (:mod:`.sampled_stability`, SPEC 15 "Stability") about itself.

About exact tracking of a reference at rest at a pose, with small errors ``e = q - q_d``
(m, (3,)), ``e_dot`` (m/s) and the estimator frozen, every law of this project commands at
sample ``k`` the slider forces (N)

    F_k = -G_p e_k - G_v e_dot_k - G_x x_k - H_m (A_p e_k + A_v e_dot_k + A_x x_k),
    x_{k+1} = T_x x_k + B_p e_k + B_v e_dot_k,

where ``H_m`` is the controller's own model of the joint-space inertia at the pose (the model
term ``Y theta_hat`` contributes ``H_m (u_dot - q_d_ddot)``, and the ``A`` matrices are
``-(u_dot - q_d_ddot)`` per unit error, 1/s^2 and 1/s), and ``x`` are the law's own states
(integrals, filters; none for most laws) as the law holds them when it computes ``F_k``, before
it updates them. A law provides this through one function registered under the controller's
kind (:func:`register_linearization`); :func:`linearize` finds it.

Left out, as they are from the plant's side (``H e_ddot = F``): terms proportional to the
reference's rate or acceleration (the A-S coupling term ``(J_P(X_d) - J_P(X_hat)) X_d_dot``,
``C u``), and friction (the model's ``f_v u``, 1.3e-4 kg/s against velocity gains of tens of
N s/m and more; the friction columns start at zero). The analysis is about the poses of the
reference.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import NamedTuple

import numpy as np


class OperatingPoint(NamedTuple):
    """One pose of the reference, where a law is linearized and its loop analysed.

    Attributes
    ----------
    period : float
        The control period ``T`` (s).
    pose : ndarray, shape (3,)
        ``X_d`` (m, m, rad).
    rate : ndarray, shape (3,)
        ``X_d_dot`` there (m/s, rad/s): its direction only, for laws that use the path's
        tangent (the linearization is at rest).
    jacobian : ndarray, shape (3, 3)
        ``J_P(X_d)`` of the controller's model (``q_dot = J_P X_dot``).
    inertia : ndarray, shape (3, 3)
        The plant's joint-space inertia ``H`` at the joint position the controller drives it
        to (kg).
    model_inertia : ndarray, shape (3, 3)
        The controller's model of it, ``H_m`` (kg), with its nominal parameters.
    """

    period: float
    pose: np.ndarray
    rate: np.ndarray
    jacobian: np.ndarray
    inertia: np.ndarray
    model_inertia: np.ndarray


class LawStates(NamedTuple):
    """A law's own linear states ``x`` (n,) and how they enter its force (see the module).

    Attributes
    ----------
    transition : ndarray, shape (n, n)
        ``T_x``.
    from_error, from_rate : ndarray, shape (n, 3)
        ``B_p`` and ``B_v`` (the period is in them: an integral has ``B_p = T I``).
    force_gain : ndarray, shape (3, n)
        ``G_x`` (N per unit of state).
    model_gain : ndarray, shape (3, n)
        ``A_x`` (m/s^2 per unit of state, multiplied by ``H_m``).
    """

    transition: np.ndarray
    from_error: np.ndarray
    from_rate: np.ndarray
    force_gain: np.ndarray
    model_gain: np.ndarray

    @property
    def count(self) -> int:
        """``n``, the number of states."""
        return self.transition.shape[0]


#: The states of a law that has none (``n = 0``).
NO_STATES = LawStates(np.zeros((0, 0)), np.zeros((0, 3)), np.zeros((0, 3)), *np.zeros((2, 3, 0)))


def error_integral(period: float, force_gain, model_gain=None) -> LawStates:
    """The integral of the leg errors as a law sums it, ``x_k = T sum_{j<k} e_j`` (m s).

    A law that adds the current sample before using its integral has ``x_k + T e_k``: give
    ``force_gain`` here and add ``T force_gain`` to its ``G_p`` (likewise the model gains).

    Parameters
    ----------
    period : float
        ``T`` (s).
    force_gain : array_like, shape (3, 3)
        ``G_i`` (N/(m s)).
    model_gain : array_like, shape (3, 3), optional
        ``A_i`` (1/s^3); default none.
    """
    force_gain = _matrix("force_gain", force_gain, (3, 3))
    model_gain = np.zeros((3, 3)) if model_gain is None else _matrix("model_gain", model_gain)
    return LawStates(np.eye(3), period * np.eye(3), np.zeros((3, 3)), force_gain, model_gain)


class LinearFeedback(NamedTuple):
    """A law's linearized feedback at one operating point (the module's ``G``, ``A`` and
    states); build it with :func:`linear_feedback`.

    Attributes
    ----------
    position, velocity : ndarray, shape (3, 3)
        ``G_p`` (N/m) and ``G_v`` (N s/m).
    model_position, model_velocity : ndarray, shape (3, 3)
        ``A_p`` (1/s^2) and ``A_v`` (1/s), multiplied by ``H_m``.
    states : LawStates
        The law's own states.
    """

    position: np.ndarray
    velocity: np.ndarray
    model_position: np.ndarray
    model_velocity: np.ndarray
    states: LawStates

    def force_matrix(self, model_inertia: np.ndarray) -> np.ndarray:
        """``K`` (3, 6 + n) with ``F_k = -K (e_k, e_dot_k, x_k)``, at ``H_m = model_inertia``."""
        return np.hstack(
            (
                self.position + model_inertia @ self.model_position,
                self.velocity + model_inertia @ self.model_velocity,
                self.states.force_gain + model_inertia @ self.states.model_gain,
            )
        )


def linear_feedback(
    position, velocity, model_position=None, model_velocity=None, states: LawStates | None = None
) -> LinearFeedback:
    """A :class:`LinearFeedback`, checked; the model gains default to zero, ``states`` to none.

    Raises
    ------
    ValueError
        If a matrix is not (3, 3) and finite, or the states' shapes do not fit together.
    """
    if states is None:
        states = NO_STATES
    else:
        count = states.count
        shapes = ((count, count), (count, 3), (count, 3), (3, count), (3, count))
        for name, shape in zip(LawStates._fields, shapes, strict=True):
            _matrix(f"states.{name}", getattr(states, name), shape)
    zero = np.zeros((3, 3))
    return LinearFeedback(
        _matrix("position", position),
        _matrix("velocity", velocity),
        zero if model_position is None else _matrix("model_position", model_position),
        zero if model_velocity is None else _matrix("model_velocity", model_velocity),
        states,
    )


def _matrix(name: str, value, shape=(3, 3)) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != shape or not np.isfinite(array).all():
        raise ValueError(
            f"{name} of shape {array.shape} is not allowed: a finite matrix of shape {shape}"
        )
    return array


#: A law's linearization: ``(settings, point) -> LinearFeedback``, ``settings`` being the
#: controller's keys (its factory's keywords, as its config option has them).
Linearization = Callable[[Mapping[str, object], OperatingPoint], LinearFeedback]
#: Controller kind -> its linearization.
LINEARIZATIONS: dict[str, Linearization] = {}


def register_linearization(*kinds: str):
    """Decorator: the function is the linearization of the controllers of these ``kinds``
    (the ``kind`` their factory gives them, which is their config option's name)."""

    def register(linearization: Linearization) -> Linearization:
        for kind in kinds:
            LINEARIZATIONS[kind] = linearization
        return linearization

    return register


def linearize(kind: str, settings: Mapping[str, object], point: OperatingPoint) -> LinearFeedback:
    """The linearized feedback of controller ``kind`` with ``settings`` at ``point``.

    Raises
    ------
    ValueError
        If no linearization is registered for ``kind`` (naming those that are), or the
        settings are not allowed (the law's own message).
    """
    linearization = LINEARIZATIONS.get(kind)
    if linearization is None:
        raise ValueError(
            f"controller = {kind!r} has no linearized feedback for the sampled-data limit; "
            f"allowed: {sorted(LINEARIZATIONS)} (a law registers one with "
            "prr_experiments.control.linear_feedback.register_linearization)"
        )
    return linearization(settings, point)
