"""Named records of the compiled robot model: what the kinematics and dynamics read and fill.

Both are ``NamedTuple``s of float arrays and scalars, which numba compiles (and caches) like
structs: a compiled function takes one ``GeometryRecord`` instead of an offset table, and one
``StateTerms`` instead of a positional tuple of nine work arrays.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Inertial entries of ``theta`` (the first five; the sixth is viscous friction).
N_INERTIAL = 5


class GeometryRecord(NamedTuple):
    """The robot's geometry as the compiled core reads it (SI units).

    Build it with :meth:`prr_experiments.robot.RobotGeometry.record`, which checks and
    normalizes the values.

    Attributes
    ----------
    guide_points : ndarray, shape (3, 2)
        A point ``g_i`` on each linear guide, fixed frame (m).
    guide_directions : ndarray, shape (3, 2)
        Unit direction ``u_i`` of each guide.
    platform_joints : ndarray, shape (3, 2)
        Platform joint ``b_i`` in the platform frame, relative to the mass centre (m).
    branches : ndarray, shape (3,)
        Assembly branch ``sigma_i`` (+1 or -1).
    stroke_limits : ndarray, shape (3, 2)
        ``[rho_min, rho_max]`` of each slider (m), infinite for none.
    link_lengths : ndarray, shape (3,)
        Each leg's link length ``L_i`` (m): the robot's ``L`` plus that leg's error.
    platform_radius : float
        Mean distance of the platform joints from the mass centre (m), a length scale.
    """

    guide_points: np.ndarray
    guide_directions: np.ndarray
    platform_joints: np.ndarray
    branches: np.ndarray
    stroke_limits: np.ndarray
    link_lengths: np.ndarray
    platform_radius: float


class StateTerms(NamedTuple):
    """Everything the dynamics needs at one state ``(X, X_dot)``, filled by
    :func:`prr_experiments.robot.dynamics.state_terms_into`.

    Attributes
    ----------
    q : ndarray, shape (3,)
        Slider positions (m).
    jacobian : ndarray, shape (3, 3)
        ``J_P`` with ``q_dot = J_P X_dot``.
    jacobian_rate : ndarray, shape (3, 3)
        ``dJ_P/dt`` along ``X_dot``.
    link_velocity, link_velocity_rate : ndarray, shape (3, 2, 3)
        ``V_i`` (link i's mass-centre velocity is ``V_i X_dot``) and its rate.
    link_spin, link_spin_rate : ndarray, shape (3, 3)
        Rows ``w_i`` (link i's angular rate is ``w_i . X_dot``) and their rates.
    mass_basis, bias_basis : ndarray, shape (5, 3, 3)
        The inertia basis: ``M = sum_k theta_k M^k`` and ``N = sum_k theta_k N^k`` over the
        five inertial parameters.
    """

    q: np.ndarray
    jacobian: np.ndarray
    jacobian_rate: np.ndarray
    link_velocity: np.ndarray
    link_velocity_rate: np.ndarray
    link_spin: np.ndarray
    link_spin_rate: np.ndarray
    mass_basis: np.ndarray
    bias_basis: np.ndarray
