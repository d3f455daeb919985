"""Geometry and inertial parameters of the P-R-R manipulator (SPEC 3.1, 3.3).

Everything here is plain data. :class:`RobotGeometry` gives the compiled kinematics its
:class:`~prr_experiments.robot.records.GeometryRecord` (:meth:`RobotGeometry.record`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

import numpy as np

from prr_experiments.robot.records import GeometryRecord

#: Order of the entries of the parameter vector ``theta`` (SPEC 3.4).
PARAMETER_NAMES = (
    "platform_mass",
    "platform_inertia",
    "link_mass",
    "link_inertia",
    "slider_effective_mass",
    "viscous_friction",
)
N_PARAMETERS = len(PARAMETER_NAMES)
#: Per-leg friction entries an adaptive controller may add to its ``theta`` (SPEC 13): the
#: Coulomb force ``F_c,i`` (N) and an extra viscous coefficient ``f_v,i`` (N s/m) of each slider.
FRICTION_PARAMETER_NAMES = (
    "coulomb_1",
    "coulomb_2",
    "coulomb_3",
    "viscous_1",
    "viscous_2",
    "viscous_3",
)
#: Every entry a controller's ``theta`` can have: the six of ``PARAMETER_NAMES``, then the
#: friction ones (a ``theta`` with them has 12 entries).
ESTIMABLE_PARAMETER_NAMES = PARAMETER_NAMES + FRICTION_PARAMETER_NAMES


def _validate_positive(name: str, value: float) -> None:
    if not (math.isfinite(value) and value > 0.0):
        raise ValueError(f"{name} = {value!r} is not allowed: it must be a finite number > 0")


def rotated_guides(directions: np.ndarray, angles) -> np.ndarray:
    """Each guide direction (row of ``directions``, (3, 2)) rotated by its angle (3,) (rad):
    a calibration error of the guides."""
    angles = np.asarray(angles, dtype=float)
    cos, sin = np.cos(angles), np.sin(angles)
    return np.column_stack(
        [
            cos * directions[:, 0] - sin * directions[:, 1],
            sin * directions[:, 0] + cos * directions[:, 1],
        ]
    )


@dataclass(frozen=True)
class RobotGeometry:
    """Layout of the three legs, in SI units.

    Parameters
    ----------
    guide_points : array_like, shape (3, 2)
        A point ``g_i`` on each linear guide, in the fixed frame (m). Slider i sits at
        ``A_i = g_i + rho_i * u_i``.
    guide_directions : array_like, shape (3, 2)
        Direction ``u_i`` of each guide; normalised on construction.
    platform_joints : array_like, shape (3, 2)
        Platform joint ``b_i`` in the platform frame, relative to the platform's mass
        centre (m).
    link_length : float
        Nominal length ``L`` of the intermediate links (m).
    branches : array_like, shape (3,)
        Assembly branch ``sigma_i`` (+1 or -1) of each leg.
    stroke_limits : array_like, shape (3, 2)
        Allowed ``[rho_min, rho_max]`` of each slider (m).
    link_length_errors : array_like, shape (3,)
        Each link's length minus ``L`` (m): leg i's link is ``L + link_length_errors[i]``
        (a manufactured robot's links differ a little; the default is the ideal robot).
    """

    guide_points: np.ndarray
    guide_directions: np.ndarray
    platform_joints: np.ndarray
    link_length: float
    branches: np.ndarray = field(default_factory=lambda: np.ones(3))
    stroke_limits: np.ndarray = field(
        default_factory=lambda: np.tile(np.array([-np.inf, np.inf]), (3, 1))
    )
    link_length_errors: np.ndarray = field(default_factory=lambda: np.zeros(3))

    def __post_init__(self) -> None:
        points = np.array(self.guide_points, dtype=float)
        directions = np.array(self.guide_directions, dtype=float)
        joints = np.array(self.platform_joints, dtype=float)
        branches = np.array(self.branches, dtype=float).reshape(-1)
        strokes = np.array(self.stroke_limits, dtype=float)
        errors = np.array(self.link_length_errors, dtype=float).reshape(-1)
        for name, value, shape in (
            ("guide_points", points, (3, 2)),
            ("guide_directions", directions, (3, 2)),
            ("platform_joints", joints, (3, 2)),
            ("branches", branches, (3,)),
            ("stroke_limits", strokes, (3, 2)),
            ("link_length_errors", errors, (3,)),
        ):
            if value.shape != shape:
                raise ValueError(f"{name} has shape {value.shape}; allowed: shape {shape}")
        for name, value in (("guide_points", points), ("platform_joints", joints)):
            if not np.all(np.isfinite(value)):
                raise ValueError(
                    f"{name} = {value.tolist()} is not allowed: entries must be finite"
                )
        norms = np.linalg.norm(directions, axis=1)
        if not np.all(np.isfinite(norms)) or np.any(norms < 1e-12):
            raise ValueError(
                f"guide_directions = {directions.tolist()} is not allowed: each row must be a "
                "finite non-zero vector"
            )
        if not np.all(np.isin(branches, (-1.0, 1.0))):
            raise ValueError(
                f"branches = {branches.tolist()} is not allowed: each must be +1 or -1"
            )
        if np.any(np.isnan(strokes)) or np.any(strokes[:, 0] >= strokes[:, 1]):
            raise ValueError(
                f"stroke_limits = {strokes.tolist()} is not allowed: each row must be [min, max] "
                "with min < max"
            )
        _validate_positive("link_length", float(self.link_length))
        for leg, error in enumerate(errors):
            _validate_positive(f"link length of leg {leg + 1}", float(self.link_length + error))
        object.__setattr__(self, "guide_points", points)
        object.__setattr__(self, "guide_directions", directions / norms[:, None])
        object.__setattr__(self, "platform_joints", joints)
        object.__setattr__(self, "branches", branches)
        object.__setattr__(self, "stroke_limits", strokes)
        object.__setattr__(self, "link_length", float(self.link_length))
        object.__setattr__(self, "link_length_errors", errors)

    @classmethod
    def default(
        cls,
        side: float = 0.1,
        link_length: float = 0.2,
        guide_distance: float = 0.12,
        guide_angles_deg: tuple[float, float, float] = (-90.0, 30.0, 150.0),
    ) -> RobotGeometry:
        """The default preset of SPEC 3.1 (our documented assumption; the paper has no layout).

        Guides on the sides of an equilateral triangle, ``g_i = d (cos t_i, sin t_i)`` with
        ``u_i`` at ``t_i + 90 deg``; platform joints at the vertices of an equilateral platform of
        side ``side``, ``b_i = (side / sqrt(3)) (cos(t_i - 60 deg), sin(t_i - 60 deg))``; all
        branches ``+1``.
        """
        angles = np.deg2rad(np.asarray(guide_angles_deg, dtype=float))
        points = guide_distance * np.column_stack([np.cos(angles), np.sin(angles)])
        directions = np.column_stack([np.cos(angles + np.pi / 2), np.sin(angles + np.pi / 2)])
        radius = side / math.sqrt(3.0)
        joint_angles = angles - np.deg2rad(60.0)
        joints = radius * np.column_stack([np.cos(joint_angles), np.sin(joint_angles)])
        return cls(points, directions, joints, link_length)

    @property
    def link_lengths(self) -> np.ndarray:
        """Each leg's link length ``L + link_length_errors`` (3,) (m)."""
        return self.link_length + self.link_length_errors

    @property
    def platform_radius(self) -> float:
        """Mean distance of the platform joints from the mass centre (m), a length scale."""
        return float(np.mean(np.linalg.norm(self.platform_joints, axis=1)))

    def record(self) -> GeometryRecord:
        """The :class:`~prr_experiments.robot.records.GeometryRecord` the compiled core takes."""
        return GeometryRecord(
            np.ascontiguousarray(self.guide_points),
            np.ascontiguousarray(self.guide_directions),
            np.ascontiguousarray(self.platform_joints),
            np.ascontiguousarray(self.branches),
            np.ascontiguousarray(self.stroke_limits),
            np.ascontiguousarray(self.link_lengths),
            self.platform_radius,
        )


@dataclass(frozen=True)
class RobotParameters:
    """Inertial, friction and transmission parameters (SI units; paper Table 1 by default).

    Parameters
    ----------
    platform_mass : float
        ``m_P`` (kg).
    platform_inertia : float
        ``I_P`` about the platform's mass centre (kg*m^2). Not in the paper; the default is a
        uniform equilateral plate, ``m_P a^2 / 12``.
    link_mass : float
        ``m`` of each intermediate link (kg).
    link_inertia : float
        ``I`` of each link about its mass centre, the midpoint (kg*m^2). Not in the paper; the
        default is a slender rod, ``m L^2 / 12``.
    slider_mass : float
        ``m_s`` of each slider (kg).
    motor_inertia : float
        ``J_m`` of each motor (kg*m^2); reflected to the slider as ``J_m (2 pi / l)^2``.
    screw_lead : float
        Ball-screw lead ``l`` (m per motor revolution).
    viscous_friction : float
        ``f_v`` (the paper's unit kg/s), a force ``-f_v rho_dot`` on each slider.
    """

    platform_mass: float = 2.5
    platform_inertia: float = 2.5 * 0.1**2 / 12.0
    link_mass: float = 0.2
    link_inertia: float = 0.2 * 0.2**2 / 12.0
    slider_mass: float = 0.2
    motor_inertia: float = 2.0e-5
    screw_lead: float = 0.006
    viscous_friction: float = 1.3e-4

    def __post_init__(self) -> None:
        for name in (
            "platform_mass",
            "platform_inertia",
            "link_mass",
            "link_inertia",
            "slider_mass",
            "screw_lead",
        ):
            _validate_positive(name, float(getattr(self, name)))
        for name in ("motor_inertia", "viscous_friction"):
            value = float(getattr(self, name))
            if not (math.isfinite(value) and value >= 0.0):
                raise ValueError(f"{name} = {value!r} is not allowed: it must be finite and >= 0")

    @property
    def transmission_ratio(self) -> float:
        """``2 pi / l`` (rad/m): motor angle per slider metre, and ``F_a = ratio * tau``."""
        return 2.0 * math.pi / self.screw_lead

    @property
    def slider_effective_mass(self) -> float:
        """``m_s + J_m (2 pi / l)^2`` (kg): slider mass with the reflected motor inertia."""
        return self.slider_mass + self.motor_inertia * self.transmission_ratio**2

    def theta(self) -> np.ndarray:
        """The parameter vector ``theta`` of SPEC 3.4, shape (6,), order :data:`PARAMETER_NAMES`."""
        return np.array(
            [
                self.platform_mass,
                self.platform_inertia,
                self.link_mass,
                self.link_inertia,
                self.slider_effective_mass,
                self.viscous_friction,
            ]
        )

    def with_payload(self, mass: float, inertia: float = 0.0) -> RobotParameters:
        """Parameters with a payload fixed at the platform's mass centre added to the platform."""
        if not (math.isfinite(mass) and mass >= 0.0):
            raise ValueError(f"payload mass = {mass!r} is not allowed: it must be finite and >= 0")
        if not (math.isfinite(inertia) and inertia >= 0.0):
            raise ValueError(
                f"payload inertia = {inertia!r} is not allowed: it must be finite and >= 0"
            )
        return replace(
            self,
            platform_mass=self.platform_mass + mass,
            platform_inertia=self.platform_inertia + inertia,
        )
