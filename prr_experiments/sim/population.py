"""A population of robots (SPEC 16): each replicate of a run is a different robot.

A robustness claim is about robots like ours, not about one robot. With
:attr:`PopulationSettings.robots` on, replicate ``r`` of a run is a robot drawn with seed
``seed + r`` from the distributions below, on top of the run's own effects: its masses, its
friction, its calibration (guide angles, link lengths), its motors' torque constants and the
timing and size of the condition's disturbance. The same seed gives the same robot whatever the
controller (the arms of a study are paired by it), and the controller's model stays nominal.

:func:`draw_robot` makes the draw (a :class:`RobotDraw`, logged per replicate by
:meth:`RobotDraw.columns`); :func:`drawn_plant` applies it to the robot and the effects.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from prr_experiments.allowed import SEED, Number, check_fields, limited
from prr_experiments.robot import PRRRobot, RobotGeometry
from prr_experiments.robot.geometry import rotated_guides
from prr_experiments.sim.effects import PlantEffects, viscous_coefficients

#: The masses a draw scales, in the order of :attr:`RobotDraw.mass_factors`.
MASS_NAMES = ("platform_mass", "platform_inertia", "link_mass", "link_inertia", "slider_mass")
#: Each robot draws from its own stream (its seed and this key), apart from every noise.
POPULATION_STREAM = 3


@dataclass(frozen=True)
class PopulationSettings:
    """The distributions robots are drawn from (SPEC 16; every spread is the half-width of a
    uniform distribution around the nominal value).

    Parameters
    ----------
    robots : bool
        Draw a robot per replicate (False: every replicate is the robot of the config).
    seed : int
        Replicate ``r`` is the robot of seed ``seed + r``.
    mass_spread : float
        ``m_P, I_P, m, I, m_s`` each times ``U(1 - spread, 1 + spread)``.
    coulomb_max : float
        Per-leg Coulomb friction ``U(0, coulomb_max)`` (N), added to the run's own.
    coulomb_velocity : float
        ``v_c`` of its smooth sign ``tanh(v / v_c)`` (m/s), where the run has no Coulomb law.
    viscous_spread : float
        Per-leg viscous friction times ``U(1 - spread, 1 + spread)``.
    guide_angle_spread : float
        Per-guide direction offset ``U(-spread, spread)`` (deg).
    link_length_spread : float
        Per-link length error ``U(-spread, spread)`` (m).
    torque_constant_spread : float
        Per-motor torque constant times ``U(1 - spread, 1 + spread)``.
    disturbance_start_spread : float
        The disturbance's start time plus ``U(-spread, spread)`` (s), not below 0.
    disturbance_magnitude_spread : float
        The disturbance's magnitude times ``U(1 - spread, 1 + spread)``.
    """

    robots: bool = False
    seed: int = limited(0, SEED)
    mass_spread: float = limited(0.10, Number(0.0, 0.5))
    coulomb_max: float = limited(15.0, Number(0.0, 200.0, unit="N"))
    coulomb_velocity: float = limited(1e-3, Number(0.0, 1.0, low_open=True, unit="m/s"))
    viscous_spread: float = limited(0.5, Number(0.0, 1.0, high_open=True))
    guide_angle_spread: float = limited(0.2, Number(0.0, 5.0, unit="deg"))
    link_length_spread: float = limited(2e-4, Number(0.0, 5e-3, unit="m"))
    torque_constant_spread: float = limited(0.03, Number(0.0, 0.5))
    disturbance_start_spread: float = limited(0.02, Number(0.0, 1.0, unit="s"))
    disturbance_magnitude_spread: float = limited(0.2, Number(0.0, 1.0))

    def __post_init__(self) -> None:
        check_fields(self, "population")


#: No population: every replicate is the config's robot.
NO_POPULATION = PopulationSettings()


@dataclass(frozen=True)
class RobotDraw:
    """One robot of the population: what differs from the nominal robot (SPEC 16).

    Attributes
    ----------
    seed : int
        The seed it was drawn from.
    mass_factors : ndarray, shape (5,)
        Factors on ``m_P, I_P, m, I, m_s`` (:data:`MASS_NAMES`).
    coulomb : ndarray, shape (3,)
        Per-leg Coulomb friction added (N).
    viscous_factors : ndarray, shape (3,)
        Per-leg factors on the viscous friction.
    guide_angle_offsets : ndarray, shape (3,)
        Per-guide direction offsets (rad).
    link_length_errors : ndarray, shape (3,)
        Per-link length errors (m).
    torque_constant_factors : ndarray, shape (3,)
        Per-motor factors on the torque constant.
    disturbance_shift : float
        Added to the disturbance's start time (s; the start is kept at 0 or later).
    disturbance_factor : float
        Factor on the disturbance's magnitude.
    """

    seed: int
    mass_factors: np.ndarray
    coulomb: np.ndarray
    viscous_factors: np.ndarray
    guide_angle_offsets: np.ndarray
    link_length_errors: np.ndarray
    torque_constant_factors: np.ndarray
    disturbance_shift: float
    disturbance_factor: float

    def columns(self) -> dict:
        """The draw as flat ``robot_*`` columns (SI units; angles in rad), for a replicate's row."""
        columns = {"robot_seed": self.seed}
        for name, factor in zip(MASS_NAMES, self.mass_factors, strict=True):
            columns[f"robot_{name}_factor"] = float(factor)
        for name in (
            "coulomb",
            "viscous_factors",
            "guide_angle_offsets",
            "link_length_errors",
            "torque_constant_factors",
        ):
            for leg, value in enumerate(getattr(self, name), start=1):
                columns[f"robot_{name}_{leg}"] = float(value)
        columns["robot_disturbance_shift"] = self.disturbance_shift
        columns["robot_disturbance_factor"] = self.disturbance_factor
        return columns


def draw_robot(settings: PopulationSettings, replicate: int) -> RobotDraw:
    """The robot of ``replicate``: seed ``settings.seed + replicate`` (independent of the
    controller and of every noise stream)."""
    seed = settings.seed + replicate
    rng = np.random.default_rng([seed, POPULATION_STREAM])

    def around_one(spread: float, size: int) -> np.ndarray:
        return 1.0 + rng.uniform(-spread, spread, size)

    # One draw order for every robot, so a robot is the same whatever is drawn after it.
    mass_factors = around_one(settings.mass_spread, len(MASS_NAMES))
    coulomb = rng.uniform(0.0, settings.coulomb_max, 3)
    viscous_factors = around_one(settings.viscous_spread, 3)
    angles = np.radians(rng.uniform(-settings.guide_angle_spread, settings.guide_angle_spread, 3))
    lengths = rng.uniform(-settings.link_length_spread, settings.link_length_spread, 3)
    torque_constants = around_one(settings.torque_constant_spread, 3)
    spread = settings.disturbance_start_spread
    shift = float(rng.uniform(-spread, spread))
    factor = float(around_one(settings.disturbance_magnitude_spread, 1)[0])
    return RobotDraw(
        seed, mass_factors, coulomb, viscous_factors, angles, lengths, torque_constants, shift,
        factor,
    )  # fmt: skip


def drawn_robot(robot: PRRRobot, draw: RobotDraw) -> PRRRobot:
    """``robot`` with the draw's masses, guide directions and link lengths."""
    parameters = robot.parameters
    scaled = {
        name: getattr(parameters, name) * factor
        for name, factor in zip(MASS_NAMES, draw.mass_factors, strict=True)
    }
    geometry = robot.geometry
    drawn_geometry = RobotGeometry(
        geometry.guide_points,
        rotated_guides(geometry.guide_directions, draw.guide_angle_offsets),
        geometry.platform_joints,
        geometry.link_length,
        geometry.branches,
        geometry.stroke_limits,
        geometry.link_length_errors + draw.link_length_errors,
    )
    return replace(robot, geometry=drawn_geometry, parameters=replace(parameters, **scaled))


def drawn_effects(
    effects: PlantEffects, draw: RobotDraw, settings: PopulationSettings, robot_viscous: float
) -> PlantEffects:
    """The run's effects on the drawn robot: its Coulomb friction added (to the static force
    too, for Stribeck and LuGre: the curve moves up, ``F_s >= F_c`` stays), its viscous
    friction scaled, its motors' torque constants scaled and the disturbance moved and scaled.
    A run without dry friction gets the Coulomb law with ``settings.coulomb_velocity``."""
    friction = effects.friction
    viscous = viscous_coefficients(effects.friction, robot_viscous) * draw.viscous_factors
    viscous = tuple(viscous.tolist())
    if friction.law == "none":
        friction = replace(
            friction,
            law="coulomb",
            coulomb=tuple(draw.coulomb.tolist()),
            coulomb_velocity=(settings.coulomb_velocity,) * 3,
            viscous=viscous,
        )
    else:
        added = {"coulomb": tuple((np.asarray(friction.coulomb) + draw.coulomb).tolist())}
        if friction.law in ("stribeck", "lugre"):
            added["static"] = tuple((np.asarray(friction.static) + draw.coulomb).tolist())
        friction = replace(friction, viscous=viscous, **added)
    actuator = effects.actuator
    gain = (1.0 + np.asarray(actuator.torque_constant_error)) * draw.torque_constant_factors
    actuator = replace(actuator, torque_constant_error=tuple((gain - 1.0).tolist()))
    disturbance = effects.disturbance
    if disturbance.kind != "none":
        disturbance = replace(
            disturbance,
            start_time=max(0.0, disturbance.start_time + draw.disturbance_shift),
            magnitude=disturbance.magnitude * draw.disturbance_factor,
        )
    return replace(effects, friction=friction, actuator=actuator, disturbance=disturbance)


def drawn_plant(
    robot: PRRRobot, effects: PlantEffects, settings: PopulationSettings, replicate: int
) -> tuple[PRRRobot, PlantEffects, RobotDraw | None]:
    """The plant robot and effects of ``replicate`` and its draw (``robot``, ``effects`` and
    None without a population)."""
    if not settings.robots:
        return robot, effects, None
    draw = draw_robot(settings, replicate)
    plant = drawn_robot(robot, draw)
    return plant, drawn_effects(effects, draw, settings, robot.parameters.viscous_friction), draw


__all__ = [
    "MASS_NAMES",
    "NO_POPULATION",
    "PopulationSettings",
    "RobotDraw",
    "draw_robot",
    "drawn_effects",
    "drawn_plant",
    "drawn_robot",
]
