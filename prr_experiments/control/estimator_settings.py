"""The estimator's settings as a user gives them (:class:`EstimatorSettings`), and the
compiled :class:`~prr_experiments.control.records.EstimatorParams` built from them
(:func:`estimator_params`: ``P(0)`` scaled along the reference, the oracle's truth)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from prr_experiments.allowed import Depends, Names, Number, Numbers, OneOf, check_fields, limited
from prr_experiments.control.excitation import excitation_floor, regressor_column_rms
from prr_experiments.control.records import EstimatorMode, EstimatorParams
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.geometry import (
    ESTIMABLE_PARAMETER_NAMES,
    FRICTION_PARAMETER_NAMES,
    N_PARAMETERS,
)

ESTIMATOR_MODES = {mode.name.lower(): mode for mode in EstimatorMode}


def parameter_count(estimated: Sequence[str]) -> int:
    """Entries of a controller's ``theta`` when ``estimated`` are adapted: 12 if any friction
    entry is among them, else 6."""
    friction = any(str(name) in FRICTION_PARAMETER_NAMES for name in estimated)
    return len(ESTIMABLE_PARAMETER_NAMES) if friction else N_PARAMETERS


def _initial_gain_spec(values) -> Numbers:
    """An explicit diagonal of ``P(0)``: one positive entry per entry of ``theta``."""
    count = parameter_count(values["estimated"])
    return Numbers(
        (count,),
        each=Number(0.0, low_open=True),
        each_text=f"{count} finite values > 0 (P(0) must be positive definite)",
    )


@dataclass(frozen=True)
class EstimatorSettings:
    """Bounded-gain-forgetting composite estimator (SPEC 5.3). The paper gives none of these.

    Parameters
    ----------
    mode : {"composite", "gradient", "oracle", "none"}
        ``composite``: tracking term plus prediction error from filtered signals (default);
        ``gradient``: tracking term only, ``P = P(0)`` fixed; ``oracle``: the prediction error
        from the *true* parameters, simulation only and labelled so in every output;
        ``none``: no adaptation.
    estimated : sequence of str
        Entries of ``theta`` that are adapted; the rest stay nominal. Default: the payload's
        two (platform mass and inertia) and the slider's effective mass (the paper's 3x3 ``P``
        implies three).
    filter_rate : float
        ``lambda_f`` of the filter ``lambda_f / (p + lambda_f)`` (1/s).
    forgetting : float
        ``lambda_0``, the maximum forgetting rate (1/s).
    adaptation_rate : float
        Sets ``P(0)``: ``P_kk(0) = adaptation_rate / rms_k^2`` with ``rms_k`` the RMS of
        regressor column k along the reference (1/s), so every estimated parameter converges
        at a comparable rate whatever its units.
    gain_bound_ratio : float
        ``k_0 = gain_bound_ratio * ||P(0)||`` (> 1: the SPEC requires ``||P(0)|| < k_0``).
    initial_gain : sequence of float, optional
        Explicit diagonal of ``P(0)`` for every parameter (6, or 12 with friction; overrides
        the scaling).
    coulomb_velocity : float
        ``v_c`` of the smooth sign ``tanh(v / v_c)`` in the Coulomb columns of the regressor
        (m/s), when ``estimated`` includes ``coulomb_i``.

    ``estimated`` may include the per-leg friction entries ``coulomb_1..3`` and
    ``viscous_1..3`` (SPEC 13): the controller's ``theta`` then has 12 entries, its regressor
    the columns ``tanh(u_i / v_c)`` and ``u_i`` (row i), and their nominal values are 0 (the
    controller starts not knowing the friction beyond Table 1's ``f_v``).
    """

    mode: str = limited("composite", OneOf(tuple(ESTIMATOR_MODES)))
    estimated: Sequence[str] = limited(
        ("platform_mass", "platform_inertia", "slider_effective_mass"),
        Names(ESTIMABLE_PARAMETER_NAMES),
    )
    filter_rate: float = limited(100.0, Number(0.0, 1e6, low_open=True, unit="1/s"))
    forgetting: float = limited(0.5, Number(0.0, 1e4, unit="1/s"))
    adaptation_rate: float = limited(20.0, Number(0.0, 1e6, low_open=True, unit="1/s"))
    # > 1: the SPEC requires ||P(0)|| < k_0.
    gain_bound_ratio: float = limited(10.0, Number(1.0, 1e12, low_open=True))
    initial_gain: Sequence[float] | None = limited(None, Depends(_initial_gain_spec))
    coulomb_velocity: float = limited(0.001, Number(0.0, 10.0, low_open=True, unit="m/s"))

    def __post_init__(self) -> None:
        check_fields(self, "estimator")
        per_leg = [name for name in self.estimated if name.startswith("viscous_")]
        if per_leg and "viscous_friction" in self.estimated:
            raise ValueError(
                f"estimator.estimated = {list(self.estimated)} is not allowed: viscous_friction "
                f"with {per_leg} (its regressor column is the sum of theirs, so the estimator "
                "cannot tell them apart); estimate one or the other"
            )

    @property
    def is_oracle(self) -> bool:
        return self.mode == "oracle"

    @property
    def parameter_count(self) -> int:
        """Entries of the controller's ``theta``: 12 if any friction entry is estimated, else 6."""
        return parameter_count(self.estimated)

    def mask(self) -> np.ndarray:
        names = ESTIMABLE_PARAMETER_NAMES[: self.parameter_count]
        return np.array([1.0 if name in self.estimated else 0.0 for name in names])


def unused_estimator() -> EstimatorParams:
    """The estimator record of a law that does not adapt (mode NONE)."""
    return EstimatorParams(
        int(EstimatorMode.NONE), np.zeros(6), np.zeros(6), 1.0, 0.0, 1.0, np.full(6, np.nan), 1e-3
    )


def _initial_gain(
    settings: EstimatorSettings, model: PRRRobot, references, theta_nominal: np.ndarray
) -> np.ndarray:
    """The diagonal of ``P(0)`` (zero where not estimated): given, or scaled by the RMS of
    each regressor column along ``references`` (SPEC 5.3)."""
    if settings.initial_gain is not None:
        initial = np.asarray(settings.initial_gain, dtype=float)
    elif references is not None:
        count = settings.parameter_count
        rms = regressor_column_rms(model, references, count, settings.coulomb_velocity)
        rms = excitation_floor(rms, theta_nominal)
        initial = settings.adaptation_rate / rms**2
    else:
        raise ValueError(
            "as_controller needs `references` (to scale P(0)) or estimator.initial_gain"
        )
    return initial * settings.mask()


def estimator_params(
    settings: EstimatorSettings,
    model: PRRRobot,
    references: np.ndarray | None,
    true_theta: np.ndarray | None,
    theta_nominal: np.ndarray,
) -> EstimatorParams:
    """The compiled estimator record of an adaptive law.

    Parameters
    ----------
    settings : EstimatorSettings
    model : PRRRobot
        The controller's model of the robot.
    references : ndarray, shape (n, 9), optional
        The reference the controller will track, to scale ``P(0)`` by regressor column RMS
        (needed unless ``settings.initial_gain`` is given or the mode is ``none``).
    true_theta : ndarray, shape (6,), optional
        The plant's true parameters, required by (and only used by) the ``oracle`` mode.
    theta_nominal : ndarray, shape (n,)
        The controller's nominal parameters (for the excitation floor of ``P(0)``).
    """
    count = settings.parameter_count
    initial = np.zeros(count)
    gain_bound = 1.0
    if settings.mode != "none":
        initial = _initial_gain(settings, model, references, theta_nominal)
        gain_bound = settings.gain_bound_ratio * max(float(np.max(initial)), 1e-300)
    theta_true = np.full(count, np.nan)
    if settings.is_oracle:
        if true_theta is None:
            raise ValueError(
                "estimator.mode = 'oracle' needs the plant's true_theta (simulation only)"
            )
        theta_true = np.zeros(count)
        true_theta = np.array(true_theta, dtype=float).reshape(-1)
        theta_true[: min(count, true_theta.size)] = true_theta[:count]
    return EstimatorParams(
        mode=int(ESTIMATOR_MODES[settings.mode]),
        estimated=settings.mask(),
        initial_gain=initial,
        filter_rate=float(settings.filter_rate),
        forgetting=float(settings.forgetting),
        gain_bound=float(gain_bound),
        theta_true=theta_true,
        coulomb_velocity=float(settings.coulomb_velocity),
    )
