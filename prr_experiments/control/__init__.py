"""Controllers (PD, plain adaptive, adaptive synchronization) and the composite estimator.

Friendly layer: :class:`Controller` and the laws' factories. Compiled layer: the records of
:mod:`~prr_experiments.control.records`, the step of :mod:`~prr_experiments.control.step`, the
laws (:mod:`~prr_experiments.control.laws`, one module each, dispatched by
:mod:`~prr_experiments.control.registry`) and the estimator
(:mod:`~prr_experiments.control.estimation`).
"""

from prr_experiments.control.controller import Controller
from prr_experiments.control.estimator_settings import EstimatorSettings
from prr_experiments.control.excitation import regressor_column_rms
from prr_experiments.control.gains import matched_adaptive_gains, printed_feedback_gains
from prr_experiments.control.laws.as_controllers import (
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
)
from prr_experiments.control.laws.pd import pd_controller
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
    "matched_adaptive_gains",
    "pd_controller",
    "printed_feedback_gains",
    "regressor_column_rms",
]
