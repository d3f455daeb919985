"""The friendly face of the compiled model: :class:`PRRRobot`.

Methods take and return numpy arrays in SI units, check their inputs and turn the core's status
codes into the exceptions of :mod:`prr_experiments.robot.errors`. Joint-space methods take
``q`` and solve the forward kinematics themselves (pass ``guess`` to pick the assembly near a
known pose).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from prr_experiments.robot import dynamics as dyn
from prr_experiments.robot import kinematics as kin
from prr_experiments.robot.errors import (
    ForwardKinematicsError,
    GuideSingularityError,
    PlatformSingularityError,
    StrokeLimitError,
    UnreachablePoseError,
)
from prr_experiments.robot.geometry import RobotGeometry, RobotParameters
from prr_experiments.robot.kinematics import FK_MAX_ITERATIONS
from prr_experiments.robot.records import GeometryRecord

#: Newton tolerance of the forward kinematics on slider positions (m).
FK_TOLERANCE = 1e-12


def _vector3(name: str, value) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != (3,):
        raise ValueError(f"{name} must have shape (3,), got {array.shape}")
    return np.ascontiguousarray(array)


@dataclass(frozen=True)
class PRRRobot:
    """A P-R-R planar parallel manipulator: geometry, parameters and singularity thresholds.

    Parameters
    ----------
    geometry : RobotGeometry
        Guides, platform joints, link length, branches and stroke limits.
    parameters : RobotParameters
        Inertial, friction and transmission parameters.
    guide_singularity_threshold : float
        Smallest allowed ``|d_i . u_i| / L`` (cosine of the angle between link i and its
        guide); below it the pose is a type (i) singularity.
    platform_singularity_threshold : float
        Smallest allowed conditioning of the direct matrix
        (:func:`~prr_experiments.robot.kinematics.platform_conditioning`, in [0, 1]); below it
        the pose is a type (ii) singularity.

    Examples
    --------
    >>> robot = PRRRobot.default()
    >>> q = robot.inverse_kinematics([0.0, 0.0, np.deg2rad(10.0)])
    >>> bool(np.allclose(q * 1e3, 137.787, atol=1e-3))
    True
    """

    geometry: RobotGeometry = field(default_factory=RobotGeometry.default)
    parameters: RobotParameters = field(default_factory=RobotParameters)
    guide_singularity_threshold: float = 0.05
    platform_singularity_threshold: float = 0.05

    def __post_init__(self) -> None:
        for name in ("guide_singularity_threshold", "platform_singularity_threshold"):
            value = float(getattr(self, name))
            if not 0.0 <= value < 1.0:
                raise ValueError(f"{name} = {value!r} is not allowed: it must be in [0, 1)")
        object.__setattr__(self, "_record", self.geometry.record())

    @classmethod
    def default(cls) -> PRRRobot:
        """Paper Table 1 parameters on the default geometry preset (SPEC 3.1)."""
        return cls()

    # ------------------------------------------------------------------ parameters
    @property
    def theta(self) -> np.ndarray:
        """Parameter vector ``theta`` (6,) of the linear parameterization (SPEC 3.4)."""
        return self.parameters.theta()

    @property
    def geometry_record(self) -> GeometryRecord:
        """The :class:`~prr_experiments.robot.records.GeometryRecord` the compiled core takes."""
        return self._record

    @property
    def link_length(self) -> float:
        return self.geometry.link_length

    def motor_torque(self, force) -> np.ndarray:
        """Motor torques (N*m) that produce the slider forces ``force`` (N)."""
        return np.asarray(force, dtype=float) / self.parameters.transmission_ratio

    def actuator_force(self, torque) -> np.ndarray:
        """Slider forces (N) of motor torques ``torque`` (N*m): ``F_a = (2 pi / l) tau``."""
        return np.asarray(torque, dtype=float) * self.parameters.transmission_ratio

    # ------------------------------------------------------------------ kinematics
    def inverse_kinematics(self, pose, check: bool = True) -> np.ndarray:
        """Slider positions ``q`` (m) of the platform pose ``X = (x, y, phi)`` (m, m, rad).

        Raises
        ------
        UnreachablePoseError
            No assembly reaches the pose.
        GuideSingularityError, PlatformSingularityError, StrokeLimitError
            With ``check=True``: the pose is (near) singular or outside the strokes.
        """
        pose = _vector3("pose", pose)
        q = np.empty(3)
        status, leg = kin.inverse_kinematics_into(self._record, pose, q)
        if status != kin.STATUS_OK:
            length = self.geometry.link_lengths[leg]
            raise UnreachablePoseError(
                f"pose X = {_format_pose(pose)} is unreachable: leg {leg + 1} cannot span the "
                f"distance from its guide with a link of length L = {length} m"
            )
        if check:
            self._check_pose_terms(pose, q)
        return q

    def singularity_measures(self, pose) -> tuple[np.ndarray, float]:
        """``(|d_i . u_i| / L for each leg, platform conditioning)`` at a reachable pose."""
        pose = _vector3("pose", pose)
        q = self.inverse_kinematics(pose, check=False)
        return self._measures(pose, q)

    def _measures(self, pose, q):
        rows = np.empty((3, 3))
        deltas = np.empty(3)
        kin.leg_terms_into(self._record, pose, q, rows, deltas)
        conditioning = kin.platform_conditioning(self._record, rows)
        return np.abs(deltas) / self.geometry.link_lengths, conditioning

    def check_pose(self, pose) -> None:
        """Raise the specific error if the pose is unreachable, singular or out of stroke."""
        self.inverse_kinematics(pose, check=True)

    def _check_pose_terms(self, pose, q) -> None:
        guide_measure, conditioning = self._measures(pose, q)
        leg = int(np.argmin(guide_measure))
        if guide_measure[leg] < self.guide_singularity_threshold:
            raise GuideSingularityError(
                f"pose X = {_format_pose(pose)} is at a guide (type i) singularity: link "
                f"{leg + 1} is nearly perpendicular to its guide (|d.u|/L = "
                f"{guide_measure[leg]:.4g} < guide_singularity_threshold = "
                f"{self.guide_singularity_threshold})"
            )
        if conditioning < self.platform_singularity_threshold:
            raise PlatformSingularityError(
                f"pose X = {_format_pose(pose)} is at a platform (type ii) singularity: the "
                f"platform can move with the sliders locked (conditioning {conditioning:.4g} < "
                f"platform_singularity_threshold = {self.platform_singularity_threshold})"
            )
        limits = self.geometry.stroke_limits
        outside = np.flatnonzero((q < limits[:, 0]) | (q > limits[:, 1]))
        if outside.size:
            leg = int(outside[0])
            raise StrokeLimitError(
                f"pose X = {_format_pose(pose)} needs slider {leg + 1} at {q[leg]:.6g} m, "
                f"outside its stroke [{limits[leg, 0]:.6g}, {limits[leg, 1]:.6g}] m"
            )

    def forward_kinematics(self, q, guess=None) -> np.ndarray:
        """Platform pose ``X`` of slider positions ``q`` (m) by Newton iteration.

        Parameters
        ----------
        q : array_like, shape (3,)
        guess : array_like, shape (3,), optional
            Starting pose; defaults to the platform's home ``(0, 0, 0)``. The solution is the
            assembly connected to the guess.

        Raises
        ------
        ForwardKinematicsError
            Newton did not converge to ``IK(X) = q`` within ``FK_TOLERANCE``.
        """
        q = _vector3("q", q)
        guess = np.zeros(3) if guess is None else _vector3("guess", guess)
        pose = np.empty(3)
        status, iterations = kin.forward_kinematics_into(
            self._record, q, guess, pose, FK_TOLERANCE, FK_MAX_ITERATIONS
        )
        if status != kin.STATUS_OK:
            raise ForwardKinematicsError(
                f"forward kinematics failed for q = {np.array2string(q, precision=6)} m from "
                f"guess {_format_pose(guess)} after {iterations} Newton steps "
                f"(status {status}: {STATUS_TEXT[status]})"
            )
        return pose

    def _terms(self, pose, pose_rate):
        pose = _vector3("pose", pose)
        pose_rate = _vector3("pose_rate", pose_rate)
        terms = dyn.new_state_terms()
        status, leg, ratio = dyn.state_terms_into(self._record, pose, pose_rate, terms)
        if status != kin.STATUS_OK:
            self.inverse_kinematics(pose, check=False)  # raises the unreachable error
        if not np.isfinite(ratio) or ratio == 0.0:
            raise GuideSingularityError(
                f"pose X = {_format_pose(pose)}: a link is exactly perpendicular to its guide"
            )
        return terms

    def jacobian(self, pose) -> np.ndarray:
        """``J_P(X)`` (3, 3) with ``q_dot = J_P X_dot`` (paper eq. 1)."""
        return self._terms(pose, np.zeros(3)).jacobian.copy()

    def jacobian_rate(self, pose, pose_rate) -> np.ndarray:
        """``dJ_P/dt`` (3, 3) along ``X_dot``, in closed form."""
        return self._terms(pose, pose_rate).jacobian_rate.copy()

    def link_velocity_maps(self, pose, pose_rate) -> dict[str, np.ndarray]:
        """Link velocity maps (paper eq. 2) and their rates.

        Returns ``{"centre": V (3, 2, 3), "centre_rate", "spin": w (3, 3), "spin_rate"}``:
        link i's mass-centre velocity is ``V[i] @ X_dot`` and its angular rate ``w[i] @ X_dot``.
        """
        terms = self._terms(pose, pose_rate)
        return {
            "centre": terms.link_velocity.copy(),
            "centre_rate": terms.link_velocity_rate.copy(),
            "spin": terms.link_spin.copy(),
            "spin_rate": terms.link_spin_rate.copy(),
        }

    # ------------------------------------------------------------------ dynamics
    def _theta(self, theta):
        return self.theta if theta is None else np.ascontiguousarray(theta, dtype=float)

    def mass_matrix(self, pose, theta=None) -> np.ndarray:
        """Platform-space inertia ``M(X)`` (3, 3), motor rotors included."""
        terms = self._terms(pose, np.zeros(3))
        out = np.empty((3, 3))
        dyn.combine_basis_into(self._theta(theta), terms.mass_basis, out)
        return out

    def inverse_dynamics(self, pose, pose_rate, pose_accel, theta=None) -> np.ndarray:
        """Slider forces ``F_a`` (N) that produce ``X_ddot`` at ``(X, X_dot)``."""
        terms = self._terms(pose, pose_rate)
        force = np.empty(3)
        dyn.slider_force_into(
            terms,
            self._theta(theta),
            _vector3("pose_rate", pose_rate),
            _vector3("pose_accel", pose_accel),
            force,
        )
        return force

    def forward_dynamics(self, pose, pose_rate, force, theta=None) -> np.ndarray:
        """Platform acceleration ``X_ddot`` under slider forces ``force`` (N)."""
        terms = self._terms(pose, pose_rate)
        accel = np.empty(3)
        dyn.platform_acceleration_into(
            terms,
            self._theta(theta),
            _vector3("pose_rate", pose_rate),
            _vector3("force", force),
            accel,
            np.empty((4, 3, 3)),
        )
        return accel

    def kinetic_energy(self, pose, pose_rate, theta=None) -> float:
        """Total kinetic energy (J) of platform, links, sliders and motor rotors."""
        terms = self._terms(pose, pose_rate)
        return float(
            dyn.kinetic_energy(terms, self._theta(theta), _vector3("pose_rate", pose_rate))
        )

    def _joint_terms(self, q, q_dot, guess):
        pose = self.forward_kinematics(q, guess)
        jac = self.jacobian(pose)
        pose_rate = np.linalg.solve(jac, _vector3("q_dot", q_dot))
        return pose_rate, self._terms(pose, pose_rate)

    def joint_inertia(self, q, guess=None, theta=None) -> np.ndarray:
        """Joint-space inertia ``H(q)`` (3, 3) of paper eq. 4 (kg)."""
        _, terms = self._joint_terms(q, np.zeros(3), guess)
        inertia = np.empty((3, 3))
        coriolis = np.empty((3, 3))
        dyn.joint_space_into(terms, self._theta(theta), inertia, coriolis)
        return inertia

    def coriolis(self, q, q_dot, guess=None, theta=None) -> np.ndarray:
        """Joint-space ``C(q, q_dot)`` (3, 3) with ``H_dot - 2C`` skew-symmetric (kg/s)."""
        _, terms = self._joint_terms(q, q_dot, guess)
        inertia = np.empty((3, 3))
        coriolis = np.empty((3, 3))
        dyn.joint_space_into(terms, self._theta(theta), inertia, coriolis)
        return coriolis

    def regressor(self, q, q_dot, ref_rate, ref_accel, guess=None) -> np.ndarray:
        """``Y(q, q_dot, u, u_dot)`` (3, 6): ``H u_dot + C u + F_v u = Y theta`` (paper eq. 5)."""
        _, terms = self._joint_terms(q, q_dot, guess)
        out = np.empty((3, 6))
        dyn.regressor_into(
            terms, _vector3("ref_rate", ref_rate), _vector3("ref_accel", ref_accel), out
        )
        return out

    def prediction_regressors(self, q, q_dot, guess=None) -> tuple[np.ndarray, ...]:
        """``(Y_H, Y_T, Y_v)``, each (3, 6): ``H q_dot``, ``C^T q_dot`` and ``F_v q_dot``."""
        pose_rate, terms = self._joint_terms(q, q_dot, guess)
        momentum = np.empty((3, 6))
        transpose = np.empty((3, 6))
        friction = np.empty((3, 6))
        dyn.prediction_regressors_into(terms, pose_rate, momentum, transpose, friction)
        return momentum, transpose, friction


STATUS_TEXT = {
    kin.STATUS_OK: "ok",
    kin.STATUS_UNREACHABLE: "unreachable pose",
    kin.STATUS_GUIDE_SINGULAR: "J_P singular (link perpendicular to its guide)",
    kin.STATUS_PLATFORM_SINGULAR: "platform singularity",
    kin.STATUS_FK_NOT_CONVERGED: "Newton did not converge",
    kin.STATUS_STROKE_LIMIT: "slider outside its stroke",
}


def _format_pose(pose) -> str:
    x, y, phi = np.asarray(pose, dtype=float)
    return f"(x={x * 1e3:.4f} mm, y={y * 1e3:.4f} mm, phi={np.rad2deg(phi):.4f} deg)"
