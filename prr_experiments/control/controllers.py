"""Controllers with one interface: ``reset()``, then ``step(t, reference, q, q_dot)`` per sample.

Each controller owns a model of the robot (its geometry and *nominal* parameters: it never sees
the plant's true ones), its settings and its state, and calls the compiled
:func:`~prr_experiments.control.core.controller_step`. The same object could drive a real
robot's loop: nothing in it refers to the simulator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.control import core
from prr_experiments.control import layout as lay
from prr_experiments.robot import PARAMETER_NAMES, PRRRobot
from prr_experiments.robot.dynamics import new_state_buffers, regressor_into, state_terms_into

ESTIMATOR_MODES = {
    "none": lay.ESTIMATOR_NONE,
    "gradient": lay.ESTIMATOR_GRADIENT,
    "composite": lay.ESTIMATOR_COMPOSITE,
    "oracle": lay.ESTIMATOR_ORACLE,
}

VARIANTS = {"printed": lay.VARIANT_PRINTED, "lyapunov": lay.VARIANT_LYAPUNOV}
ACCEL_ESTIMATES = {
    "desired": lay.ACCEL_DESIRED,
    "filtered_difference": lay.ACCEL_FILTERED_DIFFERENCE,
}

CONTROL_STATUS_TEXT = {
    lay.CONTROL_OK: "ok",
    lay.CONTROL_FK_FAILED: "the controller's forward kinematics did not converge",
    lay.CONTROL_REFERENCE_UNREACHABLE: "the reference pose is unreachable",
    lay.CONTROL_SINGULAR: "J_P is singular at the controller's pose estimate",
}


def _diagonal(name: str, value, positive: bool = True) -> np.ndarray:
    """A diagonal gain given as a scalar or three values, checked."""
    array = np.broadcast_to(np.asarray(value, dtype=float), (3,)).copy()
    if not np.all(np.isfinite(array)) or (
        np.any(array <= 0.0) if positive else np.any(array < 0.0)
    ):
        allowed = "> 0" if positive else ">= 0"
        raise ValueError(
            f"{name} = {np.asarray(value).tolist()} is not allowed: each entry {allowed}"
        )
    return array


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
        two (platform mass and inertia) and friction (the paper's 3x3 ``P`` implies three).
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
        Explicit diagonal of ``P(0)`` for all six parameters (overrides the scaling).
    """

    mode: str = "composite"
    estimated: Sequence[str] = ("platform_mass", "platform_inertia", "slider_effective_mass")
    filter_rate: float = 100.0
    forgetting: float = 0.5
    adaptation_rate: float = 20.0
    gain_bound_ratio: float = 10.0
    initial_gain: Sequence[float] | None = None

    def __post_init__(self) -> None:
        if self.mode not in ESTIMATOR_MODES:
            raise ValueError(
                f"estimator.mode = {self.mode!r} is not allowed; allowed: {sorted(ESTIMATOR_MODES)}"
            )
        unknown = [name for name in self.estimated if name not in PARAMETER_NAMES]
        if unknown:
            raise ValueError(
                f"estimator.estimated = {list(self.estimated)} is not allowed: unknown "
                f"{unknown}; allowed: {list(PARAMETER_NAMES)}"
            )
        for name in ("filter_rate", "adaptation_rate"):
            value = getattr(self, name)
            if not (math.isfinite(value) and value > 0):
                raise ValueError(f"estimator.{name} = {value!r} is not allowed: it must be > 0")
        if not (math.isfinite(self.forgetting) and self.forgetting >= 0):
            raise ValueError(f"estimator.forgetting = {self.forgetting!r} is not allowed: >= 0")
        if not (math.isfinite(self.gain_bound_ratio) and self.gain_bound_ratio > 1):
            raise ValueError(
                f"estimator.gain_bound_ratio = {self.gain_bound_ratio!r} is not allowed: it must "
                "be > 1 so that ||P(0)|| < k_0"
            )
        if self.initial_gain is not None:
            gain = np.asarray(self.initial_gain, dtype=float)
            if gain.shape != (6,) or not np.all(np.isfinite(gain)) or np.any(gain <= 0):
                raise ValueError(
                    f"estimator.initial_gain = {list(self.initial_gain)} is not allowed: six "
                    "finite values > 0 (P(0) must be positive definite)"
                )

    @property
    def is_oracle(self) -> bool:
        return self.mode == "oracle"

    def mask(self) -> np.ndarray:
        return np.array([1.0 if name in self.estimated else 0.0 for name in PARAMETER_NAMES])


@jit
def _regressor_square_sums(geom, link_length, references):
    """Sum over samples and rows of ``Y(q_d, q_d_dot, q_d_dot, q_d_ddot)**2``, per column."""
    buffers = new_state_buffers()
    regressor = np.empty((3, 6))
    sums = np.zeros(6)
    for k in range(references.shape[0]):
        pose = references[k, 0:3]
        rate = references[k, 3:6]
        status, _, _ = state_terms_into(geom, link_length, pose, rate, buffers)
        if status != 0:
            continue
        jac = buffers[1]
        q_dot = jac @ rate
        q_ddot = jac @ references[k, 6:9] + buffers[2] @ rate
        regressor_into(buffers, q_dot, q_ddot, regressor)
        for c in range(6):
            for r in range(3):
                sums[c] += regressor[r, c] ** 2
    return sums


def regressor_column_rms(model: PRRRobot, references: np.ndarray) -> np.ndarray:
    """RMS of each column of ``Y(q_d, q_d_dot, q_d_dot, q_d_ddot)`` along ``references``.

    ``references`` has shape (n, 9) (``X_d, X_d_dot, X_d_ddot``); a controller knows its own
    reference in advance, so this is available to a real one too. Columns that are zero all
    along get 1 (their parameter is then not excited; ``P(0)`` stays finite).
    """
    references = np.ascontiguousarray(references, dtype=float)
    sums = _regressor_square_sums(model.packed_geometry, model.link_length, references)
    rms = np.sqrt(sums / (3 * len(references)))
    return np.where(rms > 0, rms, 1.0)


@dataclass
class Controller:
    """A sampled-data controller of the P-R-R robot (``kind`` is ``"pd"``, ``"as"`` or
    ``"adaptive"``).

    Build one with :func:`pd_controller`, :func:`as_controller` or :func:`adaptive_controller`.
    ``step`` returns the motor torques (N*m) to hold until the next sample; ``last_output``
    holds that sample's diagnostic signals (layout ``OUTPUT_BLOCKS``).
    """

    kind: str
    model: PRRRobot
    params: np.ndarray
    estimator: EstimatorSettings | None = None
    state: np.ndarray = field(default_factory=lambda: np.zeros(lay.STATE_SIZE))
    last_output: np.ndarray = field(default_factory=lambda: np.zeros(lay.OUTPUT_SIZE))

    @property
    def control_period(self) -> float:
        return float(self.params[lay.P_DT])

    @property
    def is_oracle(self) -> bool:
        return self.estimator is not None and self.estimator.is_oracle

    def reset(self, home_pose) -> None:
        """Start a run: nominal estimates, ``P(0)``, filters at rest; FK starts at ``home_pose``."""
        self.state[lay.S_POSE : lay.S_POSE + 3] = np.asarray(home_pose, dtype=float)
        core.reset_state(self.params, self.state)

    def step(self, t: float, reference, q, q_dot) -> np.ndarray:
        """Torques (N*m) for the sample at time ``t`` (s) from the reference and measurements.

        The control laws are time-invariant, so ``t`` only labels the sample.
        """
        status = core.controller_step(
            self.model.packed_geometry,
            self.model.link_length,
            self.params,
            self.state,
            np.ascontiguousarray(reference, dtype=float),
            np.ascontiguousarray(q, dtype=float),
            np.ascontiguousarray(q_dot, dtype=float),
            self.last_output,
        )
        if status != lay.CONTROL_OK:
            raise RuntimeError(
                f"controller step at t = {t:.6g} s failed: {CONTROL_STATUS_TEXT[status]}"
            )
        return self.last_output[lay.OUTPUT_BLOCKS["torque"]].copy()

    @property
    def theta_hat(self) -> np.ndarray:
        return self.state[lay.STATE_BLOCKS["theta_hat"]].copy()

    @property
    def gain_matrix(self) -> np.ndarray:
        return self.state[lay.STATE_BLOCKS["gain_matrix"]].reshape(6, 6).copy()


def _base_params(model: PRRRobot, control_rate: float, torque_limit) -> np.ndarray:
    if not (math.isfinite(control_rate) and control_rate > 0):
        raise ValueError(f"control_rate = {control_rate!r} is not allowed: it must be > 0 (Hz)")
    params = np.zeros(lay.PARAM_SIZE)
    params[lay.P_DT] = 1.0 / control_rate
    params[lay.P_RATIO] = model.parameters.transmission_ratio
    params[lay.PARAM_BLOCKS["torque_limit"]] = (
        np.inf if torque_limit is None else _diagonal("torque_limit", torque_limit)
    )
    params[lay.PARAM_BLOCKS["theta_nominal"]] = model.theta
    params[lay.PARAM_BLOCKS["theta_true"]] = np.nan
    params[lay.P_FK_TOLERANCE] = 1e-12
    params[lay.PARAM_BLOCKS["sync_gain"]] = 1.0
    return params


def pd_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    position_gain=2.0e5,
    velocity_gain=2.0e3,
    feedforward: bool = True,
    torque_limit=None,
) -> Controller:
    """Joint-space PD, ``F_a = -K_p e - K_d e_dot`` (+ nominal inverse dynamics of the reference).

    Default gains (``K_p = 2e5 N/m``, ``K_d = 2e3 N s/m``) give each 22.1 kg (reflected) slider
    a natural frequency of 95 rad/s (15 Hz) with damping ratio 0.48: stable on the paper's move
    at 2.5-40 kHz (see ``docs/controllers.md``). They are ours, not the paper's.
    """
    params = _base_params(model, control_rate, torque_limit)
    params[lay.P_KIND] = lay.KIND_PD
    params[lay.PARAM_BLOCKS["gain_a"]] = _diagonal("position_gain", position_gain)
    params[lay.PARAM_BLOCKS["gain_b"]] = _diagonal("velocity_gain", velocity_gain)
    params[lay.P_FEEDFORWARD] = 1.0 if feedforward else 0.0
    return Controller("pd", model, params)


def as_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    sliding_gain=18.0,
    coupled_gain=50.4,
    sync_weight=1.03,
    error_gain=0.04,
    sync_gain=1.0,
    estimator: EstimatorSettings | None = None,
    references: np.ndarray | None = None,
    true_theta: np.ndarray | None = None,
    torque_limit=None,
    kind: str = "as",
    variant: str = "printed",
    accel_estimate: str = "desired",
    accel_filter_rate: float = 10_000.0,
) -> Controller:
    """Adaptive synchronization control, paper eqs. 8-18, with the SPEC 5.2 resolutions.

    Parameters
    ----------
    sliding_gain, coupled_gain, sync_weight, error_gain, sync_gain
        ``K_r``, ``K_e``, ``Gamma``, ``Lambda``, ``K_C`` (diagonal; scalars or 3 values). Defaults
        are the paper's (``K_C`` is not given: identity).
    estimator : EstimatorSettings, optional
        Default: composite BGF with :class:`EstimatorSettings` defaults.
    references : ndarray, shape (n, 9), optional
        The reference the controller will track, to scale ``P(0)`` by regressor column RMS
        (needed unless ``estimator.initial_gain`` is given or the mode is ``none``).
    true_theta : ndarray, shape (6,), optional
        The plant's true parameters, required by (and only used by) the ``oracle`` mode.
    variant : {"printed", "lyapunov"}
        ``printed``: eqs. 10-12 as printed (SPEC 5.2); ``lyapunov``: ``e* = e + Gamma int(eps)``
        with a reference velocity for which the Lyapunov argument holds exactly
        (``docs/controllers.md``).
    accel_estimate : {"desired", "filtered_difference"}
        The joint acceleration in ``u_dot`` (printed variant): ``desired`` uses ``q_d_ddot``
        (default); ``filtered_difference`` a backward difference of the measured velocity
        filtered at ``accel_filter_rate`` (rad/s). Stability limits: ``docs/controllers.md``.
    """
    if accel_estimate not in ACCEL_ESTIMATES:
        raise ValueError(
            f"accel_estimate = {accel_estimate!r} is not allowed; allowed: {list(ACCEL_ESTIMATES)}"
        )
    if not (math.isfinite(accel_filter_rate) and accel_filter_rate > 0):
        raise ValueError(
            f"accel_filter_rate = {accel_filter_rate!r} is not allowed: it must be > 0"
        )
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r} is not allowed; allowed: {list(VARIANTS)}")
    estimator = EstimatorSettings() if estimator is None else estimator
    params = _base_params(model, control_rate, torque_limit)
    params[lay.P_KIND] = lay.KIND_SYNC_ADAPTIVE
    params[lay.P_VARIANT] = VARIANTS[variant]
    params[lay.P_ACCEL_ESTIMATE] = ACCEL_ESTIMATES[accel_estimate]
    params[lay.P_ACCEL_FILTER_RATE] = accel_filter_rate
    params[lay.PARAM_BLOCKS["gain_a"]] = _diagonal("K_r", sliding_gain)
    params[lay.PARAM_BLOCKS["gain_b"]] = _diagonal("K_e", coupled_gain)
    params[lay.PARAM_BLOCKS["gamma"]] = _diagonal("Gamma", sync_weight, positive=False)
    params[lay.PARAM_BLOCKS["lambda"]] = _diagonal("Lambda", error_gain)
    params[lay.PARAM_BLOCKS["sync_gain"]] = _diagonal("K_C", sync_gain)
    params[lay.P_ESTIMATOR] = ESTIMATOR_MODES[estimator.mode]
    params[lay.P_FILTER_RATE] = estimator.filter_rate
    params[lay.P_FORGETTING] = estimator.forgetting
    mask = estimator.mask()
    params[lay.PARAM_BLOCKS["estimate_mask"]] = mask
    if estimator.mode != "none":
        if estimator.initial_gain is not None:
            initial = np.asarray(estimator.initial_gain, dtype=float)
        elif references is not None:
            initial = estimator.adaptation_rate / regressor_column_rms(model, references) ** 2
        else:
            raise ValueError(
                "as_controller needs `references` (to scale P(0)) or estimator.initial_gain"
            )
        initial = initial * mask
        params[lay.PARAM_BLOCKS["p_initial"]] = initial
        params[lay.P_GAIN_BOUND] = estimator.gain_bound_ratio * max(float(np.max(initial)), 1e-300)
    if estimator.is_oracle:
        if true_theta is None:
            raise ValueError(
                "estimator.mode = 'oracle' needs the plant's true_theta (simulation only)"
            )
        params[lay.PARAM_BLOCKS["theta_true"]] = np.asarray(true_theta, dtype=float)
    return Controller(kind, model, params, estimator)


def adaptive_controller(model: PRRRobot, **kwargs) -> Controller:
    """Plain adaptive control: the A-S controller with ``Gamma = 0`` (no synchronization term).

    The only difference from :func:`as_controller` is ``e* = e``, which keeps the comparison
    clean (SPEC 5.2).
    """
    if "sync_weight" in kwargs:
        raise TypeError("adaptive_controller has Gamma = 0 by definition; use as_controller")
    return as_controller(model, sync_weight=0.0, kind="adaptive", **kwargs)
