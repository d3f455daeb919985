"""Controllers (PD, plain adaptive, adaptive synchronization) and the composite estimator."""

from prr_experiments.control.controllers import (
    Controller,
    EstimatorSettings,
    adaptive_controller,
    as_controller,
    pd_controller,
    regressor_column_rms,
)

__all__ = [
    "Controller",
    "EstimatorSettings",
    "adaptive_controller",
    "as_controller",
    "pd_controller",
    "regressor_column_rms",
]
