"""Controllers (PD, plain adaptive, adaptive synchronization) and the composite estimator.

Friendly layer: :class:`Controller` and its factories. Compiled layer: the records of
:mod:`~prr_experiments.control.records`, the step of :mod:`~prr_experiments.control.step`, its
laws (:mod:`~prr_experiments.control.laws`) and estimator
(:mod:`~prr_experiments.control.estimation`).
"""

from prr_experiments.control.controllers import (
    Controller,
    EstimatorSettings,
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
    feedback_gains,
    matched_adaptive_gains,
    pd_controller,
    regressor_column_rms,
)
from prr_experiments.control.records import ControllerParams, ControllerState, ControlSignals

__all__ = [
    "ControlSignals",
    "Controller",
    "ControllerParams",
    "ControllerState",
    "EstimatorSettings",
    "adaptive_controller",
    "adaptive_matched_controller",
    "as_controller",
    "feedback_gains",
    "matched_adaptive_gains",
    "pd_controller",
    "regressor_column_rms",
]
