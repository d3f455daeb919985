"""The ``controller`` group (SPEC 5): the control law, its option's schema, and its gains.

A new law is one schema here (its keys, each a keyword of the law's factory, with what it
allows and when it applies), one line in :data:`GROUP` (``_law(factory)``), and its YAML in
``conf/controller/`` naming ``/schema/controller/<option>@_here_``. A law's diagonal partner
(SPEC 15) is an option of its own, ``<law>_diagonal``, with the law's keys.
"""

from __future__ import annotations

import dataclasses
import functools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from omegaconf import MISSING, DictConfig

from prr_experiments.allowed import Number, OneOf
from prr_experiments.config.groups.estimator import build_estimator
from prr_experiments.config.keys import APPLIES, SOURCE, Applies, key, setting, when
from prr_experiments.config.registry import Group, Option, build
from prr_experiments.config.values import Checked
from prr_experiments.control import (
    Controller,
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.control.laws.as_controllers import VARIANTS
from prr_experiments.control.laws.as_printed import ACCEL_ESTIMATES
from prr_experiments.control.laws.contouring import contouring_controller
from prr_experiments.control.laws.cross_coupled import cross_coupled_controller
from prr_experiments.robot import PRRRobot


def _gain(source, name: str, unit: str, zero: bool = False, applies: Applies | None = None):
    """A diagonal gain of ``source`` given as one number for every leg: > 0 (``zero``:
    >= 0), at most 1e12; ``applies``: the setting it matters under."""
    spec = Number(0.0, 1e12, low_open=not zero, unit=unit)
    return setting(source, name, spec=spec, applies=applies)


@dataclass
class ControllerConfig:
    """Base of every controller option (SPEC 5)."""

    name: str = MISSING


@dataclass
class ASConfig(ControllerConfig):
    """Adaptive synchronization, paper eqs. 8-15 (gains: the paper's; K_C: identity)."""

    name: str = "as"
    K_r: float = _gain(as_controller, "K_r", "N s/m")
    K_e: float = _gain(as_controller, "K_e", "N/m")
    # 0 makes it plain adaptive control
    Gamma: float = _gain(as_controller, "Gamma", "s", zero=True)
    Lambda: float = _gain(as_controller, "Lambda", "1/s")
    K_C: float = _gain(as_controller, "K_C", "")
    variant: str = setting(as_controller, "variant", spec=OneOf(VARIANTS))  # printed | lyapunov
    # q_ddot in u_dot: desired | filtered_difference
    accel_estimate: str = setting(
        as_controller,
        "accel_estimate",
        spec=OneOf(tuple(ACCEL_ESTIMATES)),
        applies=when("variant", "printed"),
    )
    accel_filter_rate: float = setting(
        as_controller,
        "accel_filter_rate",
        spec=Number(0.0, 1e12, low_open=True, unit="rad/s"),
        applies=when("accel_estimate", "filtered_difference"),
    )


@dataclass
class AdaptiveConfig(ControllerConfig):
    """Plain adaptive control: A-S with Gamma = 0 (K_C only scales the logged eps)."""

    name: str = "adaptive"
    # The A-S gains' defaults (adaptive_controller passes its keywords on to as_controller).
    K_r: float = _gain(as_controller, "K_r", "N s/m")
    K_e: float = _gain(as_controller, "K_e", "N/m")
    Lambda: float = _gain(as_controller, "Lambda", "1/s")
    K_C: float = _gain(as_controller, "K_C", "")


@dataclass
class AdaptiveMatchedConfig(ControllerConfig):
    """Plain adaptive control with the e_dot and e gains of the A-S controller of these A-S
    gains: K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C, Lambda' = K_r Lambda / K_r',
    K_e' = K_e (issue 16; the derived gains are in metrics.json as applied_*)."""

    name: str = "adaptive_matched"
    K_r: float = _gain(adaptive_matched_controller, "K_r", "N s/m")  # of the A-S matched
    K_e: float = _gain(adaptive_matched_controller, "K_e", "N/m")
    Gamma: float = _gain(adaptive_matched_controller, "Gamma", "s", zero=True)
    Lambda: float = _gain(adaptive_matched_controller, "Lambda", "1/s")
    K_C: float = _gain(adaptive_matched_controller, "K_C", "")


@dataclass
class PDConfig(ControllerConfig):
    """Joint-space PD with nominal feedforward (our baseline, not the paper's)."""

    name: str = "pd"
    K_p: float = _gain(pd_controller, "K_p", "N/m")
    K_d: float = _gain(pd_controller, "K_d", "N s/m")
    feedforward: bool = setting(pd_controller, "feedforward")


@dataclass
class AsDiagonalConfig(AdaptiveMatchedConfig):
    """The diagonal partner of A-S (SPEC 15): the gain-matched plain adaptive controller under
    the family's name (its keys are the A-S gains it is matched to)."""

    name: str = "as_diagonal"


@dataclass
class CrossCoupledConfig(ControllerConfig):
    """Adaptive control on Sun's leg-cross-coupled error e*_L = e + beta integral(L e)
    (SPEC 15); beta = 0 is plain adaptive control."""

    name: str = "cross_coupled"
    K_r: float = _gain(cross_coupled_controller, "K_r", "N s/m")
    K_e: float = _gain(cross_coupled_controller, "K_e", "N/m")
    Lambda: float = _gain(cross_coupled_controller, "Lambda", "1/s")
    beta: float = _gain(cross_coupled_controller, "beta", "1/s", zero=True)


@dataclass
class CrossCoupledDiagonalConfig(CrossCoupledConfig):
    """The diagonal partner of cross_coupled: L replaced by diag(L) = 2 I."""

    name: str = "cross_coupled_diagonal"


#: Contouring's base laws: their factory and whether it takes the estimator.
CONTOURING_BASES = {"adaptive": (adaptive_controller, True), "pd": (pd_controller, False)}
_ON_ADAPTIVE = when("base", "adaptive")
_ON_PD = when("base", "pd")


@dataclass
class ContouringConfig(ControllerConfig):
    """Koren's contouring correction w = -(K_c eps_c + K_cd eps_c_dot) n, by J_P^-T to the
    sliders, added to the base law (SPEC 15); K_c = K_cd = 0 is the base law. The base's gains
    are its own keys, each applying under its base."""

    name: str = "contouring"
    base: str = key("adaptive", OneOf(tuple(CONTOURING_BASES)))  # adaptive | pd
    K_c: float = _gain(contouring_controller, "K_c", "N/m", zero=True)
    K_cd: float = _gain(contouring_controller, "K_cd", "N s/m", zero=True)
    v_min: float = setting(contouring_controller, "v_min", spec=Number(0.0, 1e3, unit="m/s"))
    K_r: float = _gain(as_controller, "K_r", "N s/m", applies=_ON_ADAPTIVE)
    K_e: float = _gain(as_controller, "K_e", "N/m", applies=_ON_ADAPTIVE)
    Lambda: float = _gain(as_controller, "Lambda", "1/s", applies=_ON_ADAPTIVE)
    K_p: float = _gain(pd_controller, "K_p", "N/m", applies=_ON_PD)
    K_d: float = _gain(pd_controller, "K_d", "N s/m", applies=_ON_PD)
    feedforward: bool = setting(pd_controller, "feedforward", applies=_ON_PD)


@dataclass
class ContouringDiagonalConfig(ContouringConfig):
    """The diagonal partner of contouring: only the diagonal of the correction's joint-space
    gains K_c J_P^-T P J_P^-1, K_cd J_P^-T P J_P^-1."""

    name: str = "contouring_diagonal"


@dataclass(frozen=True)
class ControllerInputs:
    """What a controller is built on besides its own keys.

    Attributes
    ----------
    model : PRRRobot
        Its model of the robot.
    control_rate : float
        Samples per second (Hz).
    estimator : DictConfig
        The ``estimator`` group's node (built only by the laws that adapt).
    references : callable
        The reference samples, shape (n, 9), to scale the estimator's ``P(0)`` by (called
        only when the estimator needs them).
    true_theta : ndarray, shape (6,)
        The plant's parameters (the oracle estimator's only).
    torque_limit : float, optional
        Motor saturation (N*m).
    theta_nominal : ndarray, shape (6,), optional
        The controller's nominal parameters (default: the model's).
    """

    model: PRRRobot
    control_rate: float
    estimator: DictConfig
    references: Callable[[], np.ndarray]
    true_theta: np.ndarray
    torque_limit: float | None
    theta_nominal: np.ndarray | None


def _estimator_arguments(inputs: ControllerInputs) -> dict:
    """The estimator of an adaptive law and what it needs: the references to scale ``P(0)``
    by, the plant's parameters for the oracle."""
    estimator = build_estimator(inputs.estimator)
    scales_gain = estimator.mode != "none" and estimator.initial_gain is None
    return dict(
        estimator=estimator,
        references=inputs.references() if scales_gain else None,
        true_theta=inputs.true_theta if estimator.is_oracle else None,
    )


def _made(factory: Callable[..., Controller], adapts: bool, inputs: ControllerInputs, gains):
    """``factory(model, control_rate=..., <gains>, ...)`` on ``inputs``; ``adapts``: it takes
    the estimator."""
    return factory(
        inputs.model,
        control_rate=inputs.control_rate,
        torque_limit=inputs.torque_limit,
        theta_nominal=inputs.theta_nominal,
        **(_estimator_arguments(inputs) if adapts else {}),
        **gains,
    )


def _law(factory: Callable[..., Controller], adapts: bool = True, kind: str | None = None):
    """The builder of the law ``factory(model, control_rate=..., <its keys>, ...)`` makes;
    ``adapts``: it takes the estimator; ``kind``: the controller's name in outputs, where the
    option is another name of the factory's controller."""

    def controller(values: Checked, inputs: ControllerInputs) -> Controller:
        made = _made(factory, adapts, inputs, values.as_settings())
        return made if kind is None else dataclasses.replace(made, kind=kind)

    return controller


def _contouring(diagonal: bool):
    """The builder of contouring (``diagonal``: its partner): the base law from the keys that
    apply under ``base``, the correction from the others."""

    def controller(values: Checked, inputs: ControllerInputs) -> Controller:
        base_gains, correction = {}, {}
        for item in dataclasses.fields(ContouringConfig):
            if SOURCE not in item.metadata:
                continue
            applies = item.metadata.get(APPLIES)
            if applies is None:
                correction[item.metadata[SOURCE]] = values[item.name]
            elif applies.holds(values.values):
                base_gains[item.metadata[SOURCE]] = values[item.name]
        factory, adapts = CONTOURING_BASES[values["base"]]
        base = _made(factory, adapts, inputs, base_gains)
        return contouring_controller(base, diagonal=diagonal, **correction)

    return controller


GROUP = Group(
    "controller",
    "a controller",
    {
        "as": Option(ASConfig, _law(as_controller)),
        "adaptive": Option(AdaptiveConfig, _law(adaptive_controller)),
        "adaptive_matched": Option(AdaptiveMatchedConfig, _law(adaptive_matched_controller)),
        "pd": Option(PDConfig, _law(pd_controller, adapts=False)),
        "as_diagonal": Option(
            AsDiagonalConfig, _law(adaptive_matched_controller, kind="as_diagonal")
        ),
        "cross_coupled": Option(CrossCoupledConfig, _law(cross_coupled_controller)),
        "cross_coupled_diagonal": Option(
            CrossCoupledDiagonalConfig,
            _law(functools.partial(cross_coupled_controller, diagonal=True)),
        ),
        "contouring": Option(ContouringConfig, _contouring(diagonal=False)),
        "contouring_diagonal": Option(ContouringDiagonalConfig, _contouring(diagonal=True)),
    },
)


def build_controller(cfg: DictConfig, inputs: ControllerInputs) -> Controller:
    """The controller of the ``controller`` group (its law is its schema) on ``inputs``."""
    return build(GROUP, cfg, inputs)
