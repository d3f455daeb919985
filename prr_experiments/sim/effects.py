"""Real-world effects of the true plant (SPEC 13): friction, external disturbances, actuator
response. Friendly, checked settings here; the compiled records they become
(:class:`~prr_experiments.sim.records.FrictionModel`,
:class:`~prr_experiments.sim.records.Disturbance`,
:class:`~prr_experiments.sim.records.ActuatorModel`) are built by :func:`friction_model`,
:func:`disturbance_signals` and :func:`actuator_model`. Every effect is off by default (the
paper's experiment). Equations and default values: ``docs/model.md``, "Real-world effects".
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from prr_experiments.allowed import (
    SEED,
    Integer,
    Number,
    Numbers,
    OneOf,
    check_fields,
    limited,
)
from prr_experiments.sim.records import ActuatorModel, Disturbance, FrictionLaw, FrictionModel

FRICTION_LAWS = ("none", "coulomb", "stribeck", "lugre")
#: Each random effect draws from its own stream (the seed and this key), so equal seeds give
#: independent noises; the sensor noise keeps the plain seed it always had.
DISTURBANCE_STREAM = 1
ACTUATOR_STREAM = 2
#: LuGre's canonical viscous coefficient sigma_2 (N s/m, Canudas de Wit et al. 1995).
LUGRE_VISCOUS = 0.4
DISTURBANCE_KINDS = ("none", "step", "impulse", "periodic", "white_noise")
DISTURBANCE_TARGETS = ("sliders", "platform")


def _three(value):
    """``value`` as three floats when it is one number or three (one per leg); otherwise as
    given, for its spec to refuse with its words."""
    if type(value) is tuple and len(value) == 3 and all(type(v) is float for v in value):
        return value  # the common case as it is (a default stays its default object)
    if (
        isinstance(value, tuple | list)
        and len(value) == 3
        and all(isinstance(v, int | float) for v in value)
    ):
        # Without numpy: this runs for every per-leg field of every run.
        return tuple(float(v) for v in value)
    try:
        return tuple(float(v) for v in np.broadcast_to(np.asarray(value, dtype=float), (3,)))
    except (TypeError, ValueError):
        return value


def _per_leg(unit: str, positive: bool = False) -> Numbers:
    """Three numbers, one per leg, each >= 0 (``positive``: > 0)."""
    return Numbers(
        (3,),
        f"numbers (one per leg, {unit})",
        each=Number(0.0, low_open=positive),
        each_text=f"three finite numbers {'>' if positive else '>='} 0 ({unit})",
    )


def _normalized(settings, names) -> None:
    """Each per-leg field of the frozen ``settings`` as three floats."""
    for name in names:
        object.__setattr__(settings, name, _three(getattr(settings, name)))


@dataclass(frozen=True)
class FrictionSettings:
    """Friction at each slider (per leg; N, m/s). ``law`` ``none`` is the robot's own viscous
    friction ``f_v`` (paper Table 1); the others replace it by their own law, with
    ``viscous`` (None: the robot's ``f_v`` on each leg) as the viscous part.

    Parameters
    ----------
    law : {"none", "coulomb", "stribeck", "lugre"}
    coulomb : 3 floats
        ``F_c`` (N).
    static : 3 floats
        ``F_s`` (N), Stribeck and LuGre (``F_s >= F_c``).
    stribeck_velocity : 3 floats
        Stribeck: the breakaway velocity ``v_brk``; LuGre: ``v_s`` (m/s).
    coulomb_velocity : 3 floats
        ``v_c`` of the Coulomb law's smooth sign ``tanh(v / v_c)`` (m/s); the Stribeck law uses
        ``v_brk / 10`` (Simscape).
    viscous : 3 floats, optional
        ``f_v`` (N s/m); LuGre's ``sigma_2``. None: the robot's ``f_v`` (LuGre: the canonical
        0.4 N s/m).
    bristle_stiffness, bristle_damping : 3 floats
        LuGre's ``sigma_0`` (N/m) and ``sigma_1`` (N s/m).
    """

    law: str = limited("none", OneOf(FRICTION_LAWS))
    coulomb: tuple[float, float, float] = limited((8.0, 10.0, 12.0), _per_leg("N"))
    static: tuple[float, float, float] = limited((10.4, 13.0, 15.6), _per_leg("N"))
    stribeck_velocity: tuple[float, float, float] = limited(
        (0.005, 0.005, 0.005), _per_leg("m/s", positive=True)
    )
    coulomb_velocity: tuple[float, float, float] = limited(
        (0.001, 0.001, 0.001), _per_leg("m/s", positive=True)
    )
    viscous: tuple[float, float, float] | None = limited(None, _per_leg("N s/m"))
    bristle_stiffness: tuple[float, float, float] = limited(
        (1e5, 1e5, 1e5), _per_leg("N/m", positive=True)
    )
    bristle_damping: tuple[float, float, float] = limited((316.0, 316.0, 316.0), _per_leg("N s/m"))

    def __post_init__(self) -> None:
        _normalized(self, _FRICTION_PER_LEG + (("viscous",) if self.viscous is not None else ()))
        check_fields(self, "friction")
        coulomb, static = self.coulomb, self.static
        if self.law in ("stribeck", "lugre") and any(
            s < c for s, c in zip(static, coulomb, strict=True)
        ):
            raise ValueError(
                f"friction.static = {list(static)} is not allowed: each >= friction.coulomb = "
                f"{list(coulomb)} (the static force is the peak of the Stribeck curve)"
            )
        if self.law == "lugre" and any(c <= 0 for c in coulomb):
            raise ValueError(
                f"friction.coulomb = {list(coulomb)} is not allowed: each > 0 for LuGre (it "
                "divides by g(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2), which tends to F_c)"
            )


_FRICTION_PER_LEG = (
    "coulomb",
    "static",
    "stribeck_velocity",
    "coulomb_velocity",
    "bristle_stiffness",
    "bristle_damping",
)


def viscous_coefficients(settings: FrictionSettings, robot_viscous: float) -> np.ndarray:
    """The per-leg viscous coefficient (3,) (N s/m) of ``settings``' law: the robot's ``f_v``
    for ``none`` or an unset ``viscous``, LuGre's canonical one for an unset LuGre."""
    if settings.law == "none" or (settings.viscous is None and settings.law != "lugre"):
        return np.full(3, float(robot_viscous))
    if settings.viscous is None:
        return np.full(3, LUGRE_VISCOUS)
    return np.array(settings.viscous, dtype=float)


def friction_model(settings: FrictionSettings, robot_viscous: float) -> FrictionModel:
    """The compiled friction of the plant; ``robot_viscous`` is the robot's ``f_v``."""
    law = {
        "none": FrictionLaw.VISCOUS,
        "coulomb": FrictionLaw.COULOMB,
        "stribeck": FrictionLaw.STRIBECK,
        "lugre": FrictionLaw.LUGRE,
    }[settings.law]
    return FrictionModel(
        law=int(law),
        viscous=viscous_coefficients(settings, robot_viscous),
        coulomb=np.array(settings.coulomb, dtype=float),
        static=np.array(settings.static, dtype=float),
        stribeck_velocity=np.array(settings.stribeck_velocity, dtype=float),
        coulomb_velocity=np.array(settings.coulomb_velocity, dtype=float),
        bristle_stiffness=np.array(settings.bristle_stiffness, dtype=float),
        bristle_damping=np.array(settings.bristle_damping, dtype=float),
    )


@dataclass(frozen=True)
class DisturbanceSettings:
    """An external force, sampled at the control instants and held over each period.

    Parameters
    ----------
    kind : {"none", "step", "impulse", "periodic", "white_noise"}
    target : {"sliders", "platform"}
        ``sliders``: a force along each guide (N); ``platform``: a wrench ``(F_x, F_y, M_z)``
        on the platform, fixed frame (N, N, N*m).
    legs : 3 floats
        Scale of each component: a mask such as ``(1, 0, 0)`` hits leg 1 only (or, on the
        platform, ``F_x`` only).
    magnitude : float
        Peak value (N, or N*m for ``M_z``); for white noise, the standard deviation.
    start_time : float
        Onset (s).
    duration : float, optional
        How long a step lasts (None: to the end) or an impulse lasts (s; None: one period).
    frequency, phase : float
        Periodic: ``magnitude sin(2 pi f (t - start) + phase)`` (Hz, rad).
    bandwidth : float
        White noise: first-order low-pass corner (Hz) of unit-variance Gaussian samples, each
        component independent.
    seed : int
        Seed of the white noise.
    """

    kind: str = limited("none", OneOf(DISTURBANCE_KINDS))
    target: str = limited("sliders", OneOf(DISTURBANCE_TARGETS))
    legs: tuple[float, float, float] = limited(
        (1.0, 1.0, 1.0), Numbers((3,), "scales (one per leg)")
    )
    magnitude: float = limited(0.0, Number(-1e6, 1e6, unit="N"))
    start_time: float = limited(0.0, Number(0.0, 1e4, unit="s"))
    duration: float | None = limited(None, Number(0.0, 1e4, low_open=True, unit="s"))
    frequency: float = limited(10.0, Number(0.0, 1e5, low_open=True, unit="Hz"))
    phase: float = limited(0.0, Number(-1e3, 1e3, unit="rad"))
    bandwidth: float = limited(100.0, Number(0.0, 1e6, low_open=True, unit="Hz"))
    seed: int = limited(0, SEED)

    def __post_init__(self) -> None:
        _normalized(self, ("legs",))
        check_fields(self, "disturbance")


def _waveform(settings: DisturbanceSettings, times: np.ndarray, period: float, seed_offset: int):
    """The (n, 3) disturbance components at the sample times, before the ``legs`` scale."""
    n = times.size
    after = times >= settings.start_time - 1e-12
    if settings.kind == "none":
        return np.zeros((n, 3))
    if settings.kind in ("step", "impulse"):
        duration = settings.duration
        if duration is None:
            duration = math.inf if settings.kind == "step" else period
        on = after & (times < settings.start_time + duration - 1e-12)
        return np.repeat(on[:, None], 3, axis=1) * settings.magnitude
    if settings.kind == "periodic":
        wave = np.sin(
            2 * np.pi * settings.frequency * (times - settings.start_time) + settings.phase
        )
        return np.repeat((after * wave)[:, None], 3, axis=1) * settings.magnitude
    rng = np.random.default_rng([settings.seed + seed_offset, DISTURBANCE_STREAM])
    white = rng.standard_normal((n, 3))
    keep = math.exp(-2 * math.pi * settings.bandwidth * period)
    # y_k = a y_(k-1) + sqrt(1 - a^2) w_k keeps unit variance at every sample (stationary).
    filtered = np.empty((n, 3))
    filtered[0] = white[0]
    gain = math.sqrt(1.0 - keep * keep)
    for k in range(1, n):
        filtered[k] = keep * filtered[k - 1] + gain * white[k]
    return filtered * after[:, None] * settings.magnitude


def disturbance_signals(
    settings: DisturbanceSettings, times: np.ndarray, period: float, seed_offset: int = 0
) -> Disturbance:
    """The compiled disturbance over the run's sample ``times`` (``seed_offset``: replicate)."""
    scaled = _waveform(settings, times, period, seed_offset) * np.asarray(settings.legs, float)
    zeros = np.zeros((times.size, 3))
    if settings.target == "platform":
        return Disturbance(zeros, np.ascontiguousarray(scaled))
    return Disturbance(np.ascontiguousarray(scaled), zeros)


@dataclass(frozen=True)
class ActuatorSettings:
    """Between the torque command and the slider force (SPEC 13).

    Parameters
    ----------
    time_constant : float
        ``T_a`` of the first-order torque response (s); 0: ideal (the command at once).
    delay_samples : int
        Whole control periods between the command and the motor.
    torque_constant_error : 3 floats
        ``g_i``: motor i gives ``(1 + g_i) tau_cmd`` (each > -1).
    torque_noise : float
        Standard deviation of white noise added to each held command (N*m).
    seed : int
        Seed of the torque noise.
    """

    time_constant: float = limited(0.0, Number(0.0, 10.0, unit="s"))
    delay_samples: int = limited(0, Integer(0, 1000))
    torque_constant_error: tuple[float, float, float] = limited(
        (0.0, 0.0, 0.0),
        Numbers(
            (3,),
            "numbers > -1",
            each=Number(-1.0, low_open=True),
            each_text="three numbers > -1 (motor i gives (1 + g_i) times the command)",
        ),
    )
    torque_noise: float = limited(0.0, Number(0.0, 1e3, unit="N*m"))
    seed: int = limited(0, SEED)

    def __post_init__(self) -> None:
        _normalized(self, ("torque_constant_error",))
        check_fields(self, "actuator")

    @property
    def ideal(self) -> bool:
        return (
            self.time_constant == 0.0
            and self.delay_samples == 0
            and not any(self.torque_constant_error)
            and self.torque_noise == 0.0
        )


def actuator_model(
    settings: ActuatorSettings, transmission_ratio: float, n: int, seed_offset: int = 0
) -> ActuatorModel:
    """The compiled actuators over ``n`` samples (``seed_offset``: replicate)."""
    noise = np.zeros((n, 3))
    if settings.torque_noise > 0:
        rng = np.random.default_rng([settings.seed + seed_offset, ACTUATOR_STREAM])
        noise[:] = settings.torque_noise * rng.standard_normal((n, 3))
    return ActuatorModel(
        lag_rate=0.0 if settings.time_constant == 0 else 1.0 / settings.time_constant,
        delay_samples=int(settings.delay_samples),
        gain=1.0 + np.broadcast_to(np.asarray(settings.torque_constant_error, float), (3,)).copy(),
        torque_noise=noise,
        transmission_ratio=float(transmission_ratio),
    )


@dataclass(frozen=True)
class PlantEffects:
    """Every real-world effect of the true plant; the defaults are the ideal plant."""

    friction: FrictionSettings = field(default_factory=FrictionSettings)
    disturbance: DisturbanceSettings = field(default_factory=DisturbanceSettings)
    actuator: ActuatorSettings = field(default_factory=ActuatorSettings)

    def mujoco_problem(self) -> str | None:
        """Why the MuJoCo plant cannot run these effects (None if it can)."""
        if self.friction.law != "none":
            return (
                f"friction.law = {self.friction.law!r}: the MuJoCo plant has viscous friction "
                "only (its dry friction is a constraint, not the smooth laws here)"
            )
        if self.actuator.time_constant > 0:
            return (
                f"actuator.time_constant = {self.actuator.time_constant!r}: the MuJoCo plant "
                "steps once per period, so it cannot follow a torque lag within one"
            )
        return None


#: The ideal plant's effects (every default; frozen, so one instance serves every run).
IDEAL_EFFECTS = PlantEffects()
