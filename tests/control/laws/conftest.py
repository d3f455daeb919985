"""What the synchronization family's tests share: the paper move's references, whole-run
equality and random controller samples."""

import dataclasses

import numpy as np

from prr_experiments import trajectories as tr
from prr_experiments.sim import reference_samples, sample_times

PAPER_REFERENCES = reference_samples(tr.paper(), sample_times(0.03, 10_000.0))


def assert_same_run(first, second) -> None:
    """Both runs completed and every logged signal (each array of the results) is equal bit
    for bit."""
    assert first.status == second.status == "completed", (first.reason, second.reason)
    compared = []
    for item in dataclasses.fields(first):
        value = getattr(first, item.name)
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(value, getattr(second, item.name), err_msg=item.name)
            compared.append(item.name)
    # every signal of the run log (pose ... prediction_error, theta_hat, diag(P), ...)
    assert len(compared) >= 25, compared


def random_sample(robot, rng, moving: bool = True):
    """A random reference sample ``(X_d, X_d_dot, X_d_ddot)`` (9,) around the paper's workspace,
    a pose near it and measurements there: ``(reference, pose, q, q_dot)``."""
    pose_d = np.array([0.02, 0.01, np.deg2rad(30)]) + rng.uniform(-1, 1, 3) * [0.01, 0.01, 0.3]
    rate_d = rng.normal(size=3) * [0.3, 0.3, 10.0] if moving else np.zeros(3)
    reference = np.concatenate([pose_d, rate_d, rng.normal(size=3) * [50, 50, 2000]])
    pose = pose_d + rng.normal(size=3) * [1e-3, 1e-3, 1e-2]
    q = robot.inverse_kinematics(pose)
    q_dot = robot.jacobian(pose) @ (rate_d + rng.normal(size=3) * [0.05, 0.05, 2.0])
    return reference, pose, q, q_dot


def assert_relatively_close(actual, expected) -> None:
    """Equal to 1e-12 of the larger entry (rounding of forces of different sizes)."""
    scale = max(np.max(np.abs(expected)), np.max(np.abs(actual)))
    np.testing.assert_allclose(actual, expected, rtol=1e-12, atol=1e-12 * scale)


def one_period_map(
    mass_matrix, velocity_gain, position_gain, period, integral_gain=None
) -> np.ndarray:
    """The one-period map of ``H e_ddot = F``, ``F = -G_v e_dot - G_p e - G_i sigma`` held over
    ``period`` (zero-order hold: the exact map of a double integrator), ``sigma`` the Euler
    integral of ``e`` (as a law integrates it), on ``(e, e_dot[, sigma])``: (6, 6), or (9, 9)
    with ``integral_gain``. Gains (3, 3), SI units."""
    n = mass_matrix.shape[0]
    inverse = np.linalg.inv(mass_matrix)
    eye, zero = np.eye(n), np.zeros((n, n))
    gains = [position_gain, velocity_gain]
    free = np.block([[eye, period * eye], [zero, eye]])
    if integral_gain is not None:
        gains.append(integral_gain)
        free = np.block([[free, np.zeros((2 * n, n))], [period * eye, zero, eye]])
    force = -np.hstack(gains)  # F = force @ state
    held = np.vstack([0.5 * period**2 * inverse, period * inverse, *([zero] * (len(gains) - 2))])
    return free + held @ force


def spectral_radius(matrix) -> float:
    """The largest eigenvalue magnitude."""
    return float(np.max(np.abs(np.linalg.eigvals(matrix))))
