"""How much the reference excites each parameter: the RMS of each regressor column along it,
which scales the estimator's ``P(0)`` (SPEC 5.3), with a floor for parameters the reference
hardly excites."""

from __future__ import annotations

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.dynamics import (
    friction_regressor_into,
    new_state_terms,
    regressor_into,
    state_terms_into,
)
from prr_experiments.robot.geometry import N_PARAMETERS
from prr_experiments.robot.linalg import mat_vec


@jit
def _regressor_square_sums(geometry, references, count, coulomb_velocity):
    """Sum over samples and rows of ``Y(q_d, q_d_dot, q_d_dot, q_d_ddot)**2``, per column
    (``count`` columns: 6, or 12 with the friction ones)."""
    terms = new_state_terms()
    regressor = np.zeros((3, count))
    sums = np.zeros(count)
    for k in range(references.shape[0]):
        pose = references[k, 0:3]
        rate = references[k, 3:6]
        status, _, _ = state_terms_into(geometry, pose, rate, terms, True)
        if status != 0:
            continue
        jac = terms.jacobian
        q_dot = mat_vec(jac, rate)
        q_ddot = mat_vec(jac, references[k, 6:9]) + mat_vec(terms.jacobian_rate, rate)
        regressor_into(terms, q_dot, q_ddot, regressor)
        if count > 6:
            friction_regressor_into(q_dot, coulomb_velocity, regressor)
        for c in range(count):
            for r in range(3):
                sums[c] += regressor[r, c] ** 2
    return sums


def regressor_column_rms(
    model: PRRRobot, references: np.ndarray, count: int = N_PARAMETERS, coulomb_velocity=1e-3
) -> np.ndarray:
    """RMS of each column of ``Y(q_d, q_d_dot, q_d_dot, q_d_ddot)`` along ``references``.

    ``references`` has shape (n, 9) (``X_d, X_d_dot, X_d_ddot``); a controller knows its own
    reference in advance, so this is available to a real one too. Columns that are zero all
    along get 1 (their parameter is then not excited; ``P(0)`` stays finite).
    """
    references = np.ascontiguousarray(references, dtype=float)
    sums = _regressor_square_sums(
        model.geometry_record, references, int(count), float(coulomb_velocity)
    )
    rms = np.sqrt(sums / (3 * len(references)))
    return np.where(rms > 0, rms, 1.0)


#: A parameter whose share of the reference's inverse dynamics (its column's RMS times its
#: nominal value, N) is below this fraction of the largest share counts as not excited.
UNEXCITED_FRACTION = 1e-3


def excitation_floor(rms: np.ndarray, theta_nominal: np.ndarray) -> np.ndarray:
    """Column RMS values raised to at least the level at which each parameter's share of the
    force, ``rms_i |theta_i|``, is :data:`UNEXCITED_FRACTION` of the largest share.

    ``P(0) = rate / rms^2`` would otherwise be unbounded for a parameter the reference hardly
    excites (a circle at constant orientation: the platform-inertia column's RMS is 5e-14,
    ``P(0)`` 7e27), and measurement noise on ``q_dot`` alone then drives that estimate off in
    two samples.
    """
    share = rms * np.abs(theta_nominal)
    magnitude = np.abs(theta_nominal)
    floor = np.divide(
        UNEXCITED_FRACTION * share.max(),
        magnitude,
        out=np.zeros_like(rms),
        where=magnitude > 0,
    )
    return np.maximum(rms, floor)
