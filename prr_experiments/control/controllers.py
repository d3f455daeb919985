"""Controllers with one interface: ``initial_state(home_pose)``, then
``step(state, reference, q, q_dot)`` per sample.

A :class:`Controller` is immutable: it holds its model of the robot (geometry and *nominal*
parameters: it never sees the plant's true ones) and its settings, as compiled
:class:`~prr_experiments.control.records.ControllerParams`. What changes during a run lives in
a :class:`~prr_experiments.control.records.ControllerState` that each run gets fresh from
:meth:`Controller.initial_state` (the System/Context split of Drake), so one controller object
can run any number of times, in any order, with the same results. The same object could drive
a real robot's loop: nothing in it refers to the simulator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from prr_experiments._jit import jit
from prr_experiments.allowed import Depends, Names, Number, Numbers, OneOf, check_fields, limited
from prr_experiments.control.records import (
    AccelerationEstimate,
    ControlLaw,
    ControllerParams,
    ControllerState,
    ControlSignals,
    ControlStatus,
    EstimatorMode,
    EstimatorParams,
    EstimatorState,
    PDGains,
    ReferenceSample,
    SyncGains,
    new_signals,
)
from prr_experiments.control.step import controller_step
from prr_experiments.robot import PRRRobot
from prr_experiments.robot.dynamics import (
    friction_regressor_into,
    new_state_terms,
    regressor_into,
    state_terms_into,
)
from prr_experiments.robot.geometry import (
    ESTIMABLE_PARAMETER_NAMES,
    FRICTION_PARAMETER_NAMES,
    N_PARAMETERS,
)
from prr_experiments.robot.linalg import mat_vec

ESTIMATOR_MODES = {mode.name.lower(): mode for mode in EstimatorMode}
VARIANTS = ("printed", "lyapunov")
ACCEL_ESTIMATES = {estimate.name.lower(): estimate for estimate in AccelerationEstimate}

CONTROL_STATUS_TEXT = {
    ControlStatus.OK: "ok",
    ControlStatus.FK_FAILED: "the controller's forward kinematics did not converge",
    ControlStatus.REFERENCE_UNREACHABLE: "the reference pose is unreachable",
    ControlStatus.SINGULAR: "J_P is singular at the controller's pose estimate",
}

#: Newton tolerance of the controller's forward kinematics (m).
FK_TOLERANCE = 1e-12


def _diagonal(name: str, value, positive: bool = True) -> np.ndarray:
    """A diagonal gain given as a scalar or three values, checked."""
    array = np.asarray(value, dtype=float)
    if array.ndim > 1 or array.size not in (1, 3):
        raise ValueError(
            f"{name} = {array.tolist()} is not allowed: a number or three numbers (one per leg)"
        )
    array = np.broadcast_to(array, (3,)).copy()
    if not np.all(np.isfinite(array)) or (
        np.any(array <= 0.0) if positive else np.any(array < 0.0)
    ):
        allowed = "> 0" if positive else ">= 0"
        raise ValueError(
            f"{name} = {np.asarray(value).tolist()} is not allowed: each entry finite and {allowed}"
        )
    return array


def parameter_count(estimated: Sequence[str]) -> int:
    """Entries of a controller's ``theta`` when ``estimated`` are adapted: 12 if any friction
    entry is among them, else 6."""
    friction = any(str(name) in FRICTION_PARAMETER_NAMES for name in estimated)
    return len(ESTIMABLE_PARAMETER_NAMES) if friction else N_PARAMETERS


def _initial_gain(values) -> Numbers:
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
    initial_gain: Sequence[float] | None = limited(None, Depends(_initial_gain))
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
        status, _, _ = state_terms_into(geometry, pose, rate, terms)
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


@dataclass(frozen=True)
class Controller:
    """A sampled-data controller of the P-R-R robot (``kind`` is ``"pd"``, ``"as"``,
    ``"adaptive"`` or ``"adaptive_matched"``), immutable.

    Build one with :func:`pd_controller`, :func:`as_controller`, :func:`adaptive_controller` or
    :func:`adaptive_matched_controller`.
    A run starts with ``state = controller.initial_state(home_pose)``; each sample calls
    ``controller.step(state, reference, q, q_dot)``, which updates ``state`` and returns that
    sample's :class:`~prr_experiments.control.records.ControlSignals` (``.torque``: the motor
    torques (N*m) to hold until the next sample).
    """

    kind: str
    model: PRRRobot
    params: ControllerParams
    estimator: EstimatorSettings | None = None

    @property
    def control_period(self) -> float:
        return float(self.params.period)

    @property
    def is_oracle(self) -> bool:
        return self.estimator is not None and self.estimator.is_oracle

    def initial_state(self, home_pose) -> ControllerState:
        """A fresh state: ``theta_hat`` nominal, ``P = P(0)``, filters at rest, and the forward
        kinematics warm start at ``home_pose`` (a real controller knows its homing pose)."""
        estimator = self.params.estimator
        count = self.params.theta_nominal.shape[0]
        return ControllerState(
            samples=np.zeros(1, dtype=np.int64),
            pose_estimate=np.array(home_pose, dtype=float).reshape(3),
            applied_force=np.zeros(3),
            sync_integral=np.zeros(3),
            previous_q_dot=np.zeros(3),
            acceleration_estimate=np.zeros(3),
            estimator=EstimatorState(
                theta_hat=self.params.theta_nominal.copy(),
                gain=np.diag(estimator.initial_gain * estimator.estimated),
                # 1/sqrt(6) on every entry: a unit vector on the six of Table 1, and the power
                # iteration normalizes it anyway.
                norm_vector=np.full(count, 1.0 / math.sqrt(N_PARAMETERS)),
                filtered_momentum=np.zeros((3, count)),
                filtered_transpose=np.zeros((3, count)),
                filtered_friction=np.zeros((3, count)),
                previous_momentum=np.zeros((3, count)),
                previous_transpose=np.zeros((3, count)),
                previous_friction=np.zeros((3, count)),
                filtered_force=np.zeros(3),
                momentum=np.zeros((3, count)),
                transpose=np.zeros((3, count)),
                friction=np.zeros((3, count)),
                prediction=np.zeros((3, count)),
                gain_regressor=np.zeros((count, 3)),
                correction=np.zeros((count, count)),
            ),
            desired_terms=new_state_terms(),
            measured_terms=new_state_terms(),
            regressor=np.zeros((3, count)),
        )

    def step(self, state: ControllerState, reference, q, q_dot) -> ControlSignals:
        """One sample: updates ``state`` and returns this sample's signals.

        Parameters
        ----------
        state : ControllerState
            From :meth:`initial_state`, carried from sample to sample.
        reference : array_like, shape (9,)
            ``X_d, X_d_dot, X_d_ddot`` at this sample (m, rad and their rates).
        q, q_dot : array_like, shape (3,)
            Measured slider positions (m) and velocities (m/s).

        Raises
        ------
        RuntimeError
            The step could not be computed (forward kinematics failed, singular ``J_P``,
            unreachable reference).
        """
        reference = np.asarray(reference, dtype=float)
        sample = ReferenceSample(
            np.ascontiguousarray(reference[0:3]),
            np.ascontiguousarray(reference[3:6]),
            np.ascontiguousarray(reference[6:9]),
        )
        signals = new_signals()
        status = controller_step(
            self.params,
            state,
            sample,
            np.ascontiguousarray(q, dtype=float),
            np.ascontiguousarray(q_dot, dtype=float),
            signals,
        )
        if status != ControlStatus.OK:
            raise RuntimeError(f"controller step failed: {CONTROL_STATUS_TEXT[status]}")
        return signals


def _limits(torque_limit) -> np.ndarray:
    if torque_limit is None:
        return np.full(3, np.inf)
    return _diagonal("torque_limit", torque_limit)


def _control_period(control_rate: float) -> float:
    if not (math.isfinite(control_rate) and control_rate > 0):
        raise ValueError(f"control_rate = {control_rate!r} is not allowed: it must be > 0 (Hz)")
    return 1.0 / control_rate


def _nominal(model: PRRRobot, theta_nominal, count: int = N_PARAMETERS) -> np.ndarray:
    """The controller's nominal ``theta`` (``count`` entries; the friction ones start at 0)."""
    theta = np.zeros(count)
    theta[:N_PARAMETERS] = (
        model.theta
        if theta_nominal is None
        else np.array(theta_nominal, dtype=float).reshape(-1)[:N_PARAMETERS]
    )
    if theta_nominal is None:
        return theta
    if not np.all(np.isfinite(theta)) or np.any(theta[:5] <= 0) or theta[5] < 0:
        raise ValueError(
            f"theta_nominal = {theta.tolist()} is not allowed: finite, the inertial entries > 0 "
            "and the friction >= 0"
        )
    return theta


def _unused_pd() -> PDGains:
    return PDGains(np.zeros(3), np.zeros(3), False)


def _unused_sync() -> SyncGains:
    # eps is still logged under PD: with K_C = 1 it is the synchronization error's definition.
    return SyncGains(np.zeros(3), np.zeros(3), np.zeros(3), np.zeros(3), np.ones(3), 0, 1.0)


def _unused_estimator() -> EstimatorParams:
    return EstimatorParams(
        int(EstimatorMode.NONE), np.zeros(6), np.zeros(6), 1.0, 0.0, 1.0, np.full(6, np.nan), 1e-3
    )


def pd_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    K_p=2.0e5,
    K_d=2.0e3,
    feedforward: bool = True,
    torque_limit=None,
    theta_nominal: np.ndarray | None = None,
) -> Controller:
    """Joint-space PD, ``F_a = -K_p e - K_d e_dot`` (+ nominal inverse dynamics of the reference).

    ``theta_nominal`` (6,): the parameters of the feedforward (default ``model.theta``; a model
    error gives others).

    Default gains (``K_p = 2e5 N/m``, ``K_d = 2e3 N s/m``) give each 22.1 kg (reflected) slider
    a natural frequency of 95 rad/s (15 Hz) with damping ratio 0.48: stable on the paper's move
    at 2.5-40 kHz (see ``docs/controllers.md``). They are ours, not the paper's.
    """
    params = ControllerParams(
        law=int(ControlLaw.PD),
        period=_control_period(control_rate),
        transmission_ratio=float(model.parameters.transmission_ratio),
        torque_limit=_limits(torque_limit),
        fk_tolerance=FK_TOLERANCE,
        geometry=model.geometry_record,
        theta_nominal=_nominal(model, theta_nominal),
        pd=PDGains(_diagonal("K_p", K_p), _diagonal("K_d", K_d), bool(feedforward)),
        sync=_unused_sync(),
        estimator=_unused_estimator(),
    )
    return Controller("pd", model, params)


def as_controller(
    model: PRRRobot,
    control_rate: float = 10_000.0,
    K_r=18.0,
    K_e=50.4,
    Gamma=1.03,
    Lambda=0.04,
    K_C=1.0,
    estimator: EstimatorSettings | None = None,
    references: np.ndarray | None = None,
    true_theta: np.ndarray | None = None,
    torque_limit=None,
    variant: str = "printed",
    accel_estimate: str = "desired",
    accel_filter_rate: float = 10_000.0,
    kind: str = "as",
    theta_nominal: np.ndarray | None = None,
) -> Controller:
    """Adaptive synchronization control, paper eqs. 8-18, with the SPEC 5.2 resolutions.

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C
        The paper's gains (diagonal; scalars or 3 values): ``K_r`` (N s/m) on the sliding
        variable, ``K_e`` (N/m) on the coupled error, ``Gamma`` (s) the weight of the
        synchronization error, ``Lambda`` (1/s), ``K_C`` the coupling gain. Defaults are the
        paper's (``K_C`` is not given: identity).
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
    kind : str
        The label of the controller in outputs (``adaptive_controller`` passes ``"adaptive"``).
    theta_nominal : ndarray, shape (6,), optional
        The controller's nominal parameters, its starting ``theta_hat`` (default
        ``model.theta``; a model error gives others).
    """
    if accel_estimate not in ACCEL_ESTIMATES:
        raise ValueError(
            f"accel_estimate = {accel_estimate!r} is not allowed; allowed: {list(ACCEL_ESTIMATES)}"
        )
    if not (math.isfinite(accel_filter_rate) and accel_filter_rate > 0):
        raise ValueError(
            f"accel_filter_rate = {accel_filter_rate!r} is not allowed: it must be > 0 (rad/s)"
        )
    if variant not in VARIANTS:
        raise ValueError(f"variant = {variant!r} is not allowed; allowed: {list(VARIANTS)}")
    estimator = EstimatorSettings() if estimator is None else estimator
    mask = estimator.mask()
    count = estimator.parameter_count
    initial = np.zeros(count)
    gain_bound = 1.0
    if estimator.mode != "none":
        if estimator.initial_gain is not None:
            initial = np.asarray(estimator.initial_gain, dtype=float)
        elif references is not None:
            rms = regressor_column_rms(model, references, count, estimator.coulomb_velocity)
            rms = excitation_floor(rms, _nominal(model, theta_nominal, count))
            initial = estimator.adaptation_rate / rms**2
        else:
            raise ValueError(
                "as_controller needs `references` (to scale P(0)) or estimator.initial_gain"
            )
        initial = initial * mask
        gain_bound = estimator.gain_bound_ratio * max(float(np.max(initial)), 1e-300)
    theta_true = np.full(count, np.nan)
    if estimator.is_oracle:
        if true_theta is None:
            raise ValueError(
                "estimator.mode = 'oracle' needs the plant's true_theta (simulation only)"
            )
        theta_true = np.zeros(count)
        true_theta = np.array(true_theta, dtype=float).reshape(-1)
        theta_true[: min(count, true_theta.size)] = true_theta[:count]
    law = ControlLaw.AS_LYAPUNOV if variant == "lyapunov" else ControlLaw.AS_PRINTED
    params = ControllerParams(
        law=int(law),
        period=_control_period(control_rate),
        transmission_ratio=float(model.parameters.transmission_ratio),
        torque_limit=_limits(torque_limit),
        fk_tolerance=FK_TOLERANCE,
        geometry=model.geometry_record,
        theta_nominal=_nominal(model, theta_nominal, count),
        pd=_unused_pd(),
        sync=SyncGains(
            K_r=_diagonal("K_r", K_r),
            K_e=_diagonal("K_e", K_e),
            Gamma=_diagonal("Gamma", Gamma, positive=False),
            Lambda=_diagonal("Lambda", Lambda),
            K_C=_diagonal("K_C", K_C),
            acceleration_estimate=int(ACCEL_ESTIMATES[accel_estimate]),
            acceleration_filter_rate=float(accel_filter_rate),
        ),
        estimator=EstimatorParams(
            mode=int(ESTIMATOR_MODES[estimator.mode]),
            estimated=mask,
            initial_gain=initial,
            filter_rate=float(estimator.filter_rate),
            forgetting=float(estimator.forgetting),
            gain_bound=float(gain_bound),
            theta_true=theta_true,
            coulomb_velocity=float(estimator.coulomb_velocity),
        ),
    )
    return Controller(kind, model, params, estimator)


def matched_adaptive_gains(K_r, K_e, Gamma, Lambda, K_C) -> dict[str, np.ndarray]:
    """Plain adaptive gains with the same ``e_dot`` and ``e`` feedback as A-S (issue 16).

    Expanded, the printed A-S feedback ``-K_r r - K_e e*`` is

        -[K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C] e_dot - (K_r Lambda + K_e) e
            - (K_r Lambda + K_e) Gamma K_C (J_P(X_d) - J_P(X_hat)) X_d_dot,

    and plain adaptive's is ``-K_r' e_dot - (K_r' Lambda' + K_e') e``. Equal ``e_dot`` and
    ``e`` gains need

        K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C,
        Lambda' = K_r Lambda / K_r',    K_e' = K_e.

    The matched controller then differs from A-S only in the coupling term (the last one, which
    depends on the pose error through the Jacobian difference), in the ``u`` inside
    ``Y theta_hat`` and in the adaptation law.

    Parameters
    ----------
    K_r, K_e, Gamma, Lambda, K_C : float or array_like, shape (3,)
        The A-S gains (N s/m, N/m, s, 1/s, dimensionless). Every gain of this project is a
        diagonal matrix (a scalar or one value per leg): the formula is applied leg by leg,
        which is exact because diagonal matrices commute. It would not hold as written for
        full matrices (``Lambda' = K_r' ^-1 K_r Lambda`` and the order of the products would
        matter); :func:`_diagonal` refuses anything but a scalar or three values.

    Returns
    -------
    dict
        ``K_r``, ``K_e``, ``Lambda`` of the matched plain adaptive controller, each (3,).
    """
    K_r = _diagonal("K_r", K_r)
    K_e = _diagonal("K_e", K_e)
    Gamma = _diagonal("Gamma", Gamma, positive=False)
    Lambda = _diagonal("Lambda", Lambda)
    K_C = _diagonal("K_C", K_C)
    matched_K_r = K_r * (1.0 + Gamma) + (K_r * Lambda + K_e) * Gamma * K_C
    return {"K_r": matched_K_r, "K_e": K_e, "Lambda": K_r * Lambda / matched_K_r}


def feedback_gains(params: ControllerParams) -> dict[str, np.ndarray]:
    """The ``e_dot`` and ``e`` gains of an adaptive controller's feedback (printed law).

    ``velocity = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C`` (N s/m) and
    ``position = K_r Lambda + K_e`` (N/m), each (3,): the gains that
    :func:`matched_adaptive_gains` carries over to plain adaptive control.
    """
    sync = params.sync
    position = sync.K_r * sync.Lambda + sync.K_e
    velocity = sync.K_r * (1.0 + sync.Gamma) + position * sync.Gamma * sync.K_C
    return {"velocity": velocity, "position": position}


def adaptive_matched_controller(
    model: PRRRobot, K_r=18.0, K_e=50.4, Gamma=1.03, Lambda=0.04, K_C=1.0, **kwargs
) -> Controller:
    """Plain adaptive control with the ``e_dot`` and ``e`` gains of the A-S controller of these
    gains (:func:`matched_adaptive_gains`): the gain-matched ablation of issue 16.

    The arguments are the A-S gains (defaults: the paper's); the controller runs plain
    adaptive control (``Gamma = 0``) with ``K_r'``, ``Lambda'`` and ``K_e' = K_e``. ``K_C``
    only scales the logged synchronization error, as for :func:`adaptive_controller`. The
    other keywords are those of :func:`as_controller` (not ``variant``: the matching is derived
    for the printed law).
    """
    for key in ("variant", "kind"):
        if key in kwargs:
            raise TypeError(f"adaptive_matched_controller has no {key!r}: it is plain adaptive")
    matched = matched_adaptive_gains(K_r, K_e, Gamma, Lambda, K_C)
    return as_controller(model, Gamma=0.0, K_C=K_C, kind="adaptive_matched", **matched, **kwargs)


def adaptive_controller(model: PRRRobot, **kwargs) -> Controller:
    """Plain adaptive control: the A-S controller with ``Gamma = 0`` (no synchronization term).

    The only difference from :func:`as_controller` is ``e* = e``, which keeps the comparison
    clean (SPEC 5.2).
    """
    if "Gamma" in kwargs:
        raise TypeError("adaptive_controller has Gamma = 0 by definition; use as_controller")
    return as_controller(model, Gamma=0.0, kind="adaptive", **kwargs)
