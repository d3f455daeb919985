"""The result of one closed-loop run: every signal, time-major, and its run status."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from prr_experiments.robot import ESTIMABLE_PARAMETER_NAMES

if TYPE_CHECKING:
    import pandas as pd

#: Signals with shape (n, 3) and the names of their columns in :meth:`to_dataframe`.
VECTOR_SIGNALS = {
    "pose": ("x", "y", "phi"),
    "pose_rate": ("x_dot", "y_dot", "phi_dot"),
    "pose_desired": ("x_d", "y_d", "phi_d"),
    "pose_rate_desired": ("x_d_dot", "y_d_dot", "phi_d_dot"),
    "pose_estimate": ("x_hat", "y_hat", "phi_hat"),
    "q": ("q1", "q2", "q3"),
    "q_dot": ("q1_dot", "q2_dot", "q3_dot"),
    "applied_force": ("F_applied1", "F_applied2", "F_applied3"),
    "friction_force": ("F_friction1", "F_friction2", "F_friction3"),
    "q_measured": ("q1_meas", "q2_meas", "q3_meas"),
    "q_dot_measured": ("q1_dot_meas", "q2_dot_meas", "q3_dot_meas"),
    "q_desired": ("q1_d", "q2_d", "q3_d"),
    "q_dot_desired": ("q1_d_dot", "q2_d_dot", "q3_d_dot"),
    "tracking_error": ("e1", "e2", "e3"),
    "synchronization_error": ("eps1", "eps2", "eps3"),
    "coupled_error": ("e_star1", "e_star2", "e_star3"),
    "sliding_variable": ("r1", "r2", "r3"),
    "torque": ("tau1", "tau2", "tau3"),
    "force": ("F1", "F2", "F3"),
    "prediction_error": ("e_pred1", "e_pred2", "e_pred3"),
}


@dataclass
class SimulationResult:
    """All signals of a run at the control samples, in SI units, shape (n_samples, ...).

    ``status`` is ``"completed"`` or the reason the run stopped early (``"diverged"``,
    ``"left_workspace"``, ``"singular"``, ``"fk_failed"``, ``"controller_failed"``), with
    ``reason`` in words; the signals then hold what was simulated up to the failure.
    ``oracle`` is True when the estimator used the true parameters (simulation only).
    ``theta_true`` is the plant's parameters at the end of the run (after any payload step),
    ``theta_true_series`` (n_samples, same entries) those during each sample's period.
    """

    time: np.ndarray
    pose: np.ndarray
    pose_rate: np.ndarray
    pose_desired: np.ndarray
    pose_rate_desired: np.ndarray
    pose_estimate: np.ndarray
    q: np.ndarray
    q_dot: np.ndarray
    applied_force: np.ndarray
    friction_force: np.ndarray
    q_measured: np.ndarray
    q_dot_measured: np.ndarray
    q_desired: np.ndarray
    q_dot_desired: np.ndarray
    tracking_error: np.ndarray
    synchronization_error: np.ndarray
    coupled_error: np.ndarray
    sliding_variable: np.ndarray
    torque: np.ndarray
    force: np.ndarray
    prediction_error: np.ndarray
    theta_hat: np.ndarray
    gain_diagonal: np.ndarray
    status: str
    reason: str
    controller: str
    estimator: str
    oracle: bool
    theta_true: np.ndarray
    theta_true_series: np.ndarray
    theta_nominal: np.ndarray
    control_rate: float
    metadata: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "completed"

    @property
    def pose_error(self) -> np.ndarray:
        """``X - X_d`` (m, m, rad), shape (n, 3)."""
        return self.pose - self.pose_desired

    def columns(self) -> dict[str, np.ndarray]:
        """The time series as columns: one per signal component (SI units), (n,) each."""
        columns: dict[str, np.ndarray] = {"t": self.time}
        for name, labels in VECTOR_SIGNALS.items():
            values = getattr(self, name)
            for j, label in enumerate(labels):
                columns[label] = values[:, j]
        error = self.pose_error
        for j, label in enumerate(("x_err", "y_err", "phi_err")):
            columns[label] = error[:, j]
        for j, name in enumerate(ESTIMABLE_PARAMETER_NAMES[: self.theta_hat.shape[1]]):
            columns[f"theta_hat_{name}"] = self.theta_hat[:, j]
            columns[f"P_{name}"] = self.gain_diagonal[:, j]
        return columns

    def to_dataframe(self) -> pd.DataFrame:
        """One row per control sample, one column per signal component (SI units)."""
        import pandas as pd  # here: a sweep's processes start 0.3 s sooner without it

        frame = pd.DataFrame(self.columns())
        frame["status"] = self.status
        frame.attrs["oracle"] = self.oracle
        return frame

    def to_arrow(self, replicate: int | None = None):
        """The same table as :meth:`to_dataframe`, as a :class:`pyarrow.Table` built straight
        from the arrays (what ``timeseries.parquet`` holds: five times faster to write than
        through pandas); a ``replicate`` column when given."""
        import pyarrow as pa

        columns = self.columns()
        count = self.time.size
        arrays = {name: pa.array(values) for name, values in columns.items()}
        arrays["status"] = pa.array([self.status] * count, type=pa.string())
        if replicate is not None:
            arrays["replicate"] = pa.array(np.full(count, replicate, dtype=np.int64))
        return pa.table(arrays, metadata={"oracle": str(self.oracle).lower()})
