"""Metrics of a run (SPEC 7), as pure functions of arrays.

Units in the metric names: pose errors in mm (x, y) and deg (phi), torques in N*m, as the
paper's Table 2. "max" is the paper's signed maximum: the value of the sample with the largest
magnitude.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments.control.gains import leg_laplacian
from prr_experiments.robot import ESTIMABLE_PARAMETER_NAMES, PARAMETER_NAMES

AXES = ("x", "y", "phi")
#: Factor from SI to report units for each pose axis.
AXIS_SCALE = {"x": 1e3, "y": 1e3, "phi": 180.0 / np.pi}
AXIS_UNIT = {"x": "mm", "y": "mm", "phi": "deg"}
#: Path speed (m/s) at or below which the contour error is the whole position error: the
#: contouring law's default ``v_min`` (``controller=contouring``), so that the metric and the
#: law agree on where the path has a direction.
CONTOUR_SPEED_THRESHOLD = 1e-3


def signed_max(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Signed value of largest magnitude along ``axis`` (Table 2's "maximum error")."""
    values = np.asarray(values, dtype=float)
    index = np.expand_dims(np.argmax(np.abs(values), axis=axis), axis)
    return np.take_along_axis(values, index, axis=axis).squeeze(axis)


def rms(values: np.ndarray, axis: int = 0) -> np.ndarray:
    """Root mean square along ``axis``."""
    return np.sqrt(np.mean(np.square(np.asarray(values, dtype=float)), axis=axis))


def control_effort(time: np.ndarray, torque: np.ndarray) -> float:
    """``sum_i integral tau_i^2 dt`` (N^2 m^2 s) of the held torques (zero-order hold)."""
    if len(time) < 2:
        return 0.0
    widths = np.diff(time)
    return float(np.sum(np.square(torque[:-1]) * widths[:, None]))


def chattering(torque: np.ndarray) -> float:
    """RMS of the sample-to-sample change of the torques (N*m), over every motor: what noise
    and high gains cost the actuators."""
    torque = np.asarray(torque, dtype=float)
    if len(torque) < 2:
        return 0.0
    return float(rms(np.diff(torque, axis=0).ravel()))


def friction_work(time: np.ndarray, friction_force: np.ndarray, velocity: np.ndarray) -> float:
    """Work done against friction, ``sum_i integral F_f,i v_i dt`` (J), from the samples
    (rectangle rule at the control rate)."""
    if len(time) < 2:
        return 0.0
    widths = np.diff(time)
    power = np.sum(np.asarray(friction_force) * np.asarray(velocity), axis=1)
    return float(np.sum(power[:-1] * widths))


def relative_error(estimate: np.ndarray, truth: np.ndarray) -> np.ndarray:
    """``(estimate - truth) / |truth|`` elementwise; NaN where the truth is 0 (undefined)."""
    estimate = np.asarray(estimate, dtype=float)
    truth = np.asarray(truth, dtype=float)
    scale = np.abs(truth)
    out = np.full(np.broadcast(estimate, truth).shape, np.nan)
    np.divide(estimate - truth, scale, out=out, where=scale > 0)
    return out


def contour_error(
    position_error: np.ndarray,
    path_rate: np.ndarray,
    v_min: float = CONTOUR_SPEED_THRESHOLD,
) -> np.ndarray:
    """The platform's contour error ``eps_c = n^T (p - p_d)`` at each sample (SPEC 15).

    ``n`` is the desired path's normal, the tangent ``p_d_dot / |p_d_dot|`` turned by +90 deg;
    where ``|p_d_dot| <= v_min`` the path has no direction and ``eps_c`` is the whole position
    error ``|p - p_d|``. An offset along the path is no contour error; an offset across it is.

    Parameters
    ----------
    position_error : numpy.ndarray, shape (n, 2)
        ``p - p_d`` (m): on the true pose for the metrics (simulation truth).
    path_rate : numpy.ndarray, shape (n, 2) or (n, 3)
        The desired platform velocity ``p_d_dot`` (m/s; a third column, the rotation rate, is
        ignored).
    v_min : float
        The path speed (m/s) at or below which the whole position error counts.

    Returns
    -------
    numpy.ndarray, shape (n,)
        ``eps_c`` (m), signed where the path moves (positive to the left of the path).
    """
    offset = np.asarray(position_error, dtype=float)[:, :2]
    rate = np.asarray(path_rate, dtype=float)[:, :2]
    speed = np.hypot(rate[:, 0], rate[:, 1])
    moving = speed > v_min
    safe = np.where(moving, speed, 1.0)
    across = (-rate[:, 1] * offset[:, 0] + rate[:, 0] * offset[:, 1]) / safe
    return np.where(moving, across, np.hypot(offset[:, 0], offset[:, 1]))


def leg_synchronization_error(tracking_error: np.ndarray) -> np.ndarray:
    """The legs' synchronization error ``L e`` (Sun 2003; SPEC 15) at each sample.

    ``(L e)_i = 2 e_i - e_{i+1} - e_{i-1}`` with ``L`` the legs' Laplacian
    (:func:`~prr_experiments.control.gains.leg_laplacian`): zero when every leg has the same
    error, whatever its size.

    Parameters
    ----------
    tracking_error : numpy.ndarray, shape (n, 3)
        The leg errors ``e = q - q_d`` (m).

    Returns
    -------
    numpy.ndarray, shape (n, 3)
        ``L e`` (m).
    """
    return np.asarray(tracking_error, dtype=float) @ leg_laplacian().T


def norm_rms(values: np.ndarray) -> float:
    """RMS over the samples of the norm over the legs, of the finite rows; NaN if none is.

    Parameters
    ----------
    values : numpy.ndarray, shape (n, 3)
        A vector per sample (any unit; the result has the same).
    """
    norms = np.linalg.norm(np.asarray(values, dtype=float), axis=1)
    norms = norms[np.isfinite(norms)]
    return float(np.sqrt(np.mean(norms**2))) if norms.size else math.nan


def coupling_share(coupling: np.ndarray, feedback: np.ndarray) -> float:
    """The part of a law's feedback force that couples the legs, as a share of that force.

    Parameters
    ----------
    coupling : numpy.ndarray, shape (n, 3)
        The inter-leg part of the feedback force (N): the law's feedback minus its diagonal
        partner's at the same controller state
        (:func:`prr_experiments.control.coupling.coupling_parts`).
    feedback : numpy.ndarray, shape (n, 3)
        The law's feedback force (N), the same samples.

    Returns
    -------
    float
        ``RMS |coupling| / RMS |feedback|`` (norms over the legs, RMS over the samples where
        both are finite): 0 for a diagonal law; NaN when the feedback is zero throughout.
    """
    coupling, feedback = np.asarray(coupling, dtype=float), np.asarray(feedback, dtype=float)
    finite = np.all(np.isfinite(coupling), axis=1) & np.all(np.isfinite(feedback), axis=1)
    size = norm_rms(feedback[finite])
    return norm_rms(coupling[finite]) / size if size > 0 else math.nan


def coupling_metrics(feedback: np.ndarray, coupling: np.ndarray) -> dict[str, float]:
    """``feedback_force_rms_N`` and ``coupling_force_rms_N`` (RMS over the samples of the norm
    over the legs, N) and their ratio ``coupling_share`` (:func:`coupling_share`), from a
    law's feedback force and its inter-leg part, each (n, 3) in N."""
    finite = np.all(np.isfinite(coupling), axis=1) & np.all(np.isfinite(feedback), axis=1)
    return {
        "feedback_force_rms_N": norm_rms(feedback[finite]),
        "coupling_force_rms_N": norm_rms(coupling[finite]),
        "coupling_share": coupling_share(coupling, feedback),
    }


def synchronization_metrics(result) -> dict[str, float]:
    """The synchronization family's metrics of a run on the simulation's truth (SPEC 15).

    Keys: ``contour_err_rms_mm`` and ``contour_err_max_mm`` (RMS and largest ``|eps_c|`` of
    :func:`contour_error` on the true pose, mm) and ``leg_sync_err_rms_mm`` (RMS of ``|L e|``,
    :func:`leg_synchronization_error` of the true slider positions' errors ``q - q_d``, mm).
    """
    contour = np.abs(contour_error(result.pose_error[:, :2], result.pose_rate_desired)) * 1e3
    legs = leg_synchronization_error(result.q - result.q_desired) * 1e3
    return {
        "contour_err_rms_mm": float(rms(contour)),
        "contour_err_max_mm": float(np.max(contour)),
        "leg_sync_err_rms_mm": norm_rms(legs),
    }


def axis_key(axis: str, statistic: str) -> str:
    """Name of a pose-error metric, e.g. ``x_err_max_mm``."""
    return f"{axis}_err_{statistic}_{AXIS_UNIT[axis]}"


def objective_names() -> list[str]:
    """Every numeric metric a sweep can optimise (keys of :func:`run_metrics`)."""
    names = [axis_key(axis, stat) for axis in AXES for stat in ("max", "rms", "final")]
    names += [f"torque{motor}_max_Nm" for motor in (1, 2, 3)]
    names += [
        "torque_max_Nm",
        "position_err_rms_mm",
        "position_err_max_mm",
        "control_effort_N2m2s",
        "sync_err_rms_mm_s",
        "sync_err_max_mm_s",
        "tracking_err_rms_mm",
        "tracking_err_max_mm",
        "torque_chatter_rms_Nm",
        "friction_work_J",
        "contour_err_rms_mm",
        "contour_err_max_mm",
        "leg_sync_err_rms_mm",
    ]
    for leg in (1, 2, 3):
        names += [f"e{leg}_rms_mm", f"e{leg}_max_mm", f"eps{leg}_rms_mm_s", f"eps{leg}_max_mm_s"]
    names += [f"theta_{name}_final_rel_err" for name in PARAMETER_NAMES]
    return names


def run_status(result) -> dict[str, float | str | bool]:
    """What a run was and how it ended: ``status``, ``reason``, the controller, estimator and
    plant, the control rate, the samples and the simulated time."""
    return {
        "status": result.status,
        "reason": result.reason,
        "controller": result.controller,
        "estimator": result.estimator,
        "oracle": bool(result.oracle),
        "control_rate_Hz": float(result.control_rate),
        "samples": int(result.time.size),
        "plant": result.metadata.get("plant", "model"),
        "simulated_time_s": float(result.time[-1]) if result.time.size else 0.0,
    }


def pose_metrics(result) -> dict[str, float]:
    """The platform's pose error (mm, deg): each axis's signed max, RMS and final value, and
    the position error's RMS and max. A run with samples."""
    metrics = {}
    error = result.pose_error
    for j, axis in enumerate(AXES):
        scaled = error[:, j] * AXIS_SCALE[axis]
        metrics[axis_key(axis, "max")] = float(signed_max(scaled))
        metrics[axis_key(axis, "rms")] = float(rms(scaled))
        metrics[axis_key(axis, "final")] = float(scaled[-1])
    position_error = np.linalg.norm(error[:, :2], axis=1) * 1e3
    metrics["position_err_rms_mm"] = float(rms(position_error))
    metrics["position_err_max_mm"] = float(np.max(position_error))
    return metrics


def torque_metrics(result) -> dict[str, float]:
    """Each motor's peak torque and the largest (N*m). A run with samples."""
    peak = np.max(np.abs(result.torque), axis=0)
    metrics = {f"torque{motor + 1}_max_Nm": float(peak[motor]) for motor in range(3)}
    metrics["torque_max_Nm"] = float(np.max(peak))
    return metrics


def joint_metrics(result) -> dict[str, float]:
    """The rest of a run's metrics (a run with samples): control effort, the paper's tracking
    and synchronization errors (per leg too), chatter, friction work, the synchronization
    family's metrics, the constraint residual (MuJoCo) and the estimates' final errors."""
    metrics = {"control_effort_N2m2s": control_effort(result.time, result.torque)}
    metrics["sync_err_rms_mm_s"] = float(
        rms(np.linalg.norm(result.synchronization_error, axis=1)) * 1e3
    )
    tracking = np.linalg.norm(result.tracking_error, axis=1) * 1e3
    synchronization = np.linalg.norm(result.synchronization_error, axis=1) * 1e3
    metrics["tracking_err_rms_mm"] = float(rms(tracking))
    metrics["tracking_err_max_mm"] = float(np.max(tracking))
    metrics["sync_err_max_mm_s"] = float(np.max(synchronization))
    for leg in range(3):
        error = result.tracking_error[:, leg] * 1e3
        eps = result.synchronization_error[:, leg] * 1e3
        metrics[f"e{leg + 1}_rms_mm"] = float(rms(error))
        metrics[f"e{leg + 1}_max_mm"] = float(signed_max(error))
        metrics[f"eps{leg + 1}_rms_mm_s"] = float(rms(eps))
        metrics[f"eps{leg + 1}_max_mm_s"] = float(signed_max(eps))
    metrics["torque_chatter_rms_Nm"] = chattering(result.torque)
    metrics["friction_work_J"] = friction_work(result.time, result.friction_force, result.q_dot)
    metrics.update(synchronization_metrics(result))
    if "constraint_residual_max_m" in result.metadata:
        metrics["constraint_residual_max_m"] = result.metadata["constraint_residual_max_m"]
    final_error = relative_error(result.theta_hat[-1], result.theta_true)
    names = ESTIMABLE_PARAMETER_NAMES[: final_error.size]
    for name, value in zip(names, final_error, strict=True):
        metrics[f"theta_{name}_final_rel_err"] = float(value)
    return metrics


#: The parts of :func:`run_metrics`, in the order of its keys.
METRIC_PARTS = (pose_metrics, torque_metrics, joint_metrics)


def run_metrics(result) -> dict[str, float | str | bool]:
    """Every metric of a :class:`~prr_experiments.sim.SimulationResult`, flat, report units:
    :func:`run_status` and, for a run with samples, each of :data:`METRIC_PARTS`."""
    metrics = run_status(result)
    if result.time.size == 0:
        return metrics
    for part in METRIC_PARTS:
        metrics.update(part(result))
    return metrics


#: Per-replicate bookkeeping, not metrics to summarize.
REPLICATE_KEYS = ("replicate", "sensor_seed", "disturbance_seed", "actuator_seed", "mismatch_seed")


def mean_interval(values: np.ndarray, confidence: float = 0.95) -> tuple[float, float]:
    """Bootstrap interval (BCa, scipy.stats.bootstrap, fixed seed) of the mean of ``values``;
    ``(v, v)`` when every value is ``v``, NaNs when fewer than two values are finite."""
    from scipy.stats import bootstrap

    values = np.asarray(values, dtype=float)
    values = values[np.isfinite(values)]
    if values.size < 2:
        return math.nan, math.nan
    if np.ptp(values) == 0.0:
        return float(values[0]), float(values[0])
    result = bootstrap(
        (values,), np.mean, confidence_level=confidence, n_resamples=2000, random_state=0
    )
    low, high = result.confidence_interval
    return float(low), float(high)


def replicate_summary(rows: list[dict]) -> dict:
    """The metrics of a replicated run from its replicates' metrics (``rows``).

    Each numeric metric is the median over the completed replicates, with ``<metric>_mean``,
    ``<metric>_ci_low`` and ``<metric>_ci_high`` (95 % bootstrap interval of the mean) beside
    it; ``replicates`` is their number and ``replicates_completed`` how many completed. The
    status is ``completed`` if every replicate completed, else the first failure's, with a
    reason that says how many failed.
    """
    completed = [row for row in rows if row["status"] == "completed"]
    first = rows[0]
    summary: dict = {
        key: first[key]
        for key in first
        if not isinstance(first[key], int | float) or isinstance(first[key], bool)
    }
    summary.pop("status", None)
    summary.pop("reason", None)
    failed = [row for row in rows if row["status"] != "completed"]
    summary["status"] = "completed" if not failed else failed[0]["status"]
    summary["reason"] = (
        ""
        if not failed
        else f"{len(failed)} of {len(rows)} replicates failed; the first: {failed[0]['reason']}"
    )
    summary["replicates"] = len(rows)
    summary["replicates_completed"] = len(completed)
    # Every metric any completed replicate has (a replicate that failed at its first sample
    # has only the header keys).
    numeric = []
    for row in completed or rows:
        for key, value in row.items():
            is_number = isinstance(value, int | float) and not isinstance(value, bool)
            if is_number and key not in REPLICATE_KEYS and key not in numeric:
                numeric.append(key)
    for key in numeric:
        values = np.array([row.get(key, math.nan) for row in completed], dtype=float)
        if values.size == 0:
            continue
        summary[key] = float(np.median(values))
        summary[f"{key}_mean"] = float(np.mean(values))
        summary[f"{key}_ci_low"], summary[f"{key}_ci_high"] = mean_interval(values)
    return summary
