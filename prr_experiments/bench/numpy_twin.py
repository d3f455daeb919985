"""Plain-numpy reference implementation of the per-step work, for the benchmark.

The same equations as the compiled core (plant derivative, controller step with its forward
kinematics and composite estimator), written the way one would in numpy without numba:
vectorized over the three legs, a new array per operation. ``prr-bench`` times both in the
same process; ``tests/bench/test_reference.py`` checks that they agree.
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments.control.laws.as_printed import AccelerationEstimate, PrintedASLaw
from prr_experiments.control.laws.pd import PDLaw
from prr_experiments.control.records import ControllerParams, EstimatorMode
from prr_experiments.robot import PRRRobot

ROTATE = np.array([[0.0, -1.0], [1.0, 0.0]])  # E, the 90-degree rotation


class NumpyModel:
    """The robot's kinematics and dynamics in plain numpy."""

    def __init__(self, robot: PRRRobot):
        geometry = robot.geometry
        self.guide_points = geometry.guide_points
        self.directions = geometry.guide_directions
        self.normals = geometry.guide_directions @ ROTATE.T
        self.joints = geometry.platform_joints
        self.branches = geometry.branches
        self.length = geometry.link_lengths  # (3,), one per leg

    def inverse_kinematics(self, pose):
        rotation = np.array(
            [[math.cos(pose[2]), -math.sin(pose[2])], [math.sin(pose[2]), math.cos(pose[2])]]
        )
        offsets = self.joints @ rotation.T
        w = pose[:2] + offsets - self.guide_points
        along = np.sum(w * self.directions, axis=1)
        across = np.sum(w * self.normals, axis=1)
        radicand = self.length**2 - across**2
        if np.any(radicand < 0):
            return None, offsets
        return along + self.branches * np.sqrt(radicand), offsets

    def terms(self, pose, rate):
        """q, J, J_dot and the inertia basis (M^k, N^k) at ``(X, X_dot)``."""
        q, offsets = self.inverse_kinematics(pose)
        u = self.directions
        rotated = offsets @ ROTATE.T
        d = pose[:2] + offsets - self.guide_points - q[:, None] * u
        delta = np.sum(d * u, axis=1)
        direct = np.column_stack([d, np.sum(d * rotated, axis=1)])
        jac = direct / delta[:, None]
        joint_rate = jac @ rate
        d_rate = rate[:2] + rate[2] * rotated - joint_rate[:, None] * u
        delta_rate = np.sum(d_rate * u, axis=1)
        direct_rate = np.column_stack(
            [d_rate, np.sum(d_rate * rotated, axis=1) - rate[2] * np.sum(d * offsets, axis=1)]
        )
        jac_rate = direct_rate / delta[:, None] - direct * (delta_rate / delta**2)[:, None]
        k_b = np.zeros((3, 2, 3))
        k_b[:, 0, 0] = 1.0
        k_b[:, 1, 1] = 1.0
        k_b[:, :, 2] = rotated
        k_b_rate = np.zeros((3, 2, 3))
        k_b_rate[:, :, 2] = -rate[2] * offsets
        u_j = u[:, :, None] * jac[:, None, :]
        u_j_rate = u[:, :, None] * jac_rate[:, None, :]
        centre = 0.5 * (u_j + k_b)
        centre_rate = 0.5 * (u_j_rate + k_b_rate)
        d_map = k_b - u_j
        d_map_rate = k_b_rate - u_j_rate
        spin = np.einsum("li,lic->lc", d @ ROTATE.T, d_map) / self.length[:, None] ** 2
        spin_rate = (
            np.einsum("li,lic->lc", d_rate @ ROTATE.T, d_map)
            + np.einsum("li,lic->lc", d @ ROTATE.T, d_map_rate)
        ) / self.length[:, None] ** 2
        mass_basis = np.zeros((5, 3, 3))
        bias_basis = np.zeros((5, 3, 3))
        mass_basis[0] = np.diag([1.0, 1.0, 0.0])
        mass_basis[1] = np.diag([0.0, 0.0, 1.0])
        mass_basis[2] = np.einsum("lrc,lrk->ck", centre, centre)
        bias_basis[2] = np.einsum("lrc,lrk->ck", centre, centre_rate)
        mass_basis[3] = spin.T @ spin
        bias_basis[3] = spin.T @ spin_rate
        mass_basis[4] = jac.T @ jac
        bias_basis[4] = jac.T @ jac_rate
        return q, jac, jac_rate, mass_basis, bias_basis

    def plant_derivative(self, theta, state, force):
        """``d/dt (X, X_dot)`` under slider forces ``force``."""
        pose, rate = state[:3], state[3:]
        _, jac, _, mass_basis, bias_basis = self.terms(pose, rate)
        mass = np.tensordot(theta[:5], mass_basis, axes=1)
        bias = np.tensordot(theta[:5], bias_basis, axes=1)
        rhs = jac.T @ (force - theta[5] * (jac @ rate)) - bias @ rate
        return np.concatenate([rate, np.linalg.solve(mass, rhs)])

    def regressor(self, jac, jac_rate, mass_basis, bias_basis, ref_rate, ref_accel):
        jac_inv = np.linalg.inv(jac)
        v = jac_inv @ ref_rate
        a = jac_inv @ (ref_accel - jac_rate @ v)
        columns = jac_inv.T @ (mass_basis @ a + bias_basis @ v).T  # (3, 5)
        return np.column_stack([columns, ref_rate])

    def forward_kinematics(self, q, guess, tolerance=1e-12, iterations=50):
        pose = guess.copy()
        for _ in range(iterations):
            q_pose, _ = self.inverse_kinematics(pose)
            residual = q_pose - q
            if np.max(np.abs(residual)) <= tolerance:
                return pose
            _, jac, _, _, _ = self.terms(pose, np.zeros(3))
            step = np.linalg.solve(jac, residual)
            scale = 1.0
            while self.inverse_kinematics(pose - scale * step)[0] is None:
                scale *= 0.5
            pose = pose - scale * step
        return None


class NumpyController:
    """The A-S / adaptive / PD step of :mod:`prr_experiments.control.step` in plain numpy.

    Reads the same :class:`~prr_experiments.control.records.ControllerParams` and keeps its
    state in attributes.
    """

    def __init__(self, robot: PRRRobot, params: ControllerParams, home_pose):
        law = params.law
        printed = isinstance(law, PrintedASLaw)
        if not isinstance(law, PDLaw) and not (
            printed and law.acceleration_estimate == AccelerationEstimate.DESIRED
        ):
            raise NotImplementedError(
                "the numpy reference implements the printed A-S variant with accel_estimate "
                "'desired' only"
            )
        self.model = NumpyModel(robot)
        self.params = params
        estimator = params.estimator
        self.pose = np.asarray(home_pose, dtype=float).copy()
        self.theta_hat = params.theta_nominal.copy()
        self.gain = np.diag(estimator.initial_gain * estimator.estimated)
        self.norm_vector = np.full(6, 1 / math.sqrt(6))
        self.filtered = np.zeros((3, 3, 6))
        self.previous = None
        self.filtered_force = np.zeros(3)
        self.applied_force = np.zeros(3)

    def step(self, reference, q, q_dot):
        params, model = self.params, self.model
        law = params.law
        is_pd = isinstance(law, PDLaw)
        pose_d, rate_d, accel_d = reference[:3], reference[3:6], reference[6:]
        q_d, jac_d, jac_d_rate, _, _ = model.terms(pose_d, rate_d)
        q_d_dot = jac_d @ rate_d
        q_d_ddot = jac_d @ accel_d + jac_d_rate @ rate_d
        self.pose = model.forward_kinematics(q, self.pose, params.fk_tolerance)
        _, jac, _, _, _ = model.terms(self.pose, np.zeros(3))
        pose_rate = np.linalg.solve(jac, q_dot)
        _, jac, jac_rate, mass_basis, bias_basis = model.terms(self.pose, pose_rate)
        error, error_rate = q - q_d, q_dot - q_d_dot
        if is_pd:
            force = -law.K_p * error - law.K_d * error_rate
            if law.feedforward:
                _, _, _, mb, nb = model.terms(pose_d, rate_d)
                theta = params.theta_nominal
                mass = np.tensordot(theta[:5], mb, axes=1)
                bias = np.tensordot(theta[:5], nb, axes=1)
                force = force + np.linalg.solve(jac_d.T, mass @ accel_d + bias @ rate_d)
                force = force + theta[5] * q_d_dot
            regressor = sliding = None
        else:
            sync_gains = law.gains
            sync = sync_gains.K_C * (q_dot - jac @ rate_d)
            gamma, lam = sync_gains.Gamma, sync_gains.Lambda
            coupled = error + gamma * sync
            ref_rate = q_d_dot - gamma * error_rate - lam * coupled
            sliding = q_dot - ref_rate
            sync_rate = sync_gains.K_C * (q_d_ddot - jac_rate @ rate_d - jac @ accel_d)
            ref_accel = q_d_ddot - lam * (error_rate + gamma * sync_rate)
            regressor = model.regressor(jac, jac_rate, mass_basis, bias_basis, ref_rate, ref_accel)
            force = regressor @ self.theta_hat - sync_gains.K_r * sliding - sync_gains.K_e * coupled
        ratio = params.transmission_ratio
        torque = np.clip(force / ratio, -params.torque_limit, params.torque_limit)
        force = torque * ratio
        if not is_pd and params.estimator.mode != EstimatorMode.NONE:
            self._estimate(pose_rate, jac, jac_rate, mass_basis, bias_basis, regressor, sliding)
        self.applied_force = force
        return torque

    def _estimate(self, pose_rate, jac, jac_rate, mass_basis, bias_basis, regressor, sliding):
        estimator = self.params.estimator
        dt, rate_f = self.params.period, estimator.filter_rate
        mode = estimator.mode
        jac_inv_t = np.linalg.inv(jac).T
        momentum = jac_inv_t @ (mass_basis @ pose_rate).T
        coriolis = (
            np.einsum("kcr,c->kr", bias_basis, pose_rate)
            - (jac_rate.T @ (jac_inv_t @ (mass_basis @ pose_rate).T)).T
        )
        current = np.zeros((3, 3, 6))
        current[0, :, :5] = momentum
        current[1, :, :5] = jac_inv_t @ coriolis.T
        current[2, :, 5] = jac @ pose_rate
        previous = current if self.previous is None else self.previous
        alpha = math.exp(-rate_f * dt)
        self.filtered = alpha * self.filtered + (1 - alpha) * 0.5 * (previous + current)
        self.previous = current
        self.filtered_force = alpha * self.filtered_force + (1 - alpha) * self.applied_force
        prediction = rate_f * (current[0] - self.filtered[0]) - self.filtered[1] + self.filtered[2]
        if mode == EstimatorMode.COMPOSITE:
            error = prediction @ self.theta_hat - self.filtered_force
        elif mode == EstimatorMode.ORACLE:
            error = prediction @ (self.theta_hat - estimator.theta_true)
        else:
            error = np.zeros(3)
        if mode in (EstimatorMode.COMPOSITE, EstimatorMode.ORACLE):
            for _ in range(2):
                product = self.gain @ self.norm_vector
                size = np.linalg.norm(product)
                if size == 0:
                    break
                self.norm_vector = product / size
            norm = self.norm_vector @ self.gain @ self.norm_vector
            forgetting = estimator.forgetting * (1 - norm / estimator.gain_bound)
            keep = 1 - forgetting * dt
            pw = self.gain @ prediction.T
            inner = prediction @ pw + (keep / dt) * np.eye(3)
            self.gain = (self.gain - pw @ np.linalg.solve(inner, pw.T)) / keep
            self.gain = 0.5 * (self.gain + self.gain.T)
        drive = regressor.T @ sliding + prediction.T @ error
        self.theta_hat = self.theta_hat - dt * (self.gain @ drive) * estimator.estimated


def numpy_closed_loop(robot, params, theta_true, references, substeps):
    """The fixed-step closed loop (exact sensors) in plain numpy; returns the torques (n, 3)."""
    model = NumpyModel(robot)
    controller = NumpyController(robot, params, references[0, :3])
    dt = params.period
    h = dt / substeps
    state = np.concatenate([references[0, :3], references[0, 3:6]])
    torques = np.empty((references.shape[0], 3))
    ratio = params.transmission_ratio
    for k, reference in enumerate(references):
        q, _ = model.inverse_kinematics(state[:3])
        _, jac, _, _, _ = model.terms(state[:3], np.zeros(3))
        torques[k] = controller.step(reference, q, jac @ state[3:])
        force = torques[k] * ratio
        for _ in range(substeps):
            k1 = model.plant_derivative(theta_true, state, force)
            k2 = model.plant_derivative(theta_true, state + 0.5 * h * k1, force)
            k3 = model.plant_derivative(theta_true, state + 0.5 * h * k2, force)
            k4 = model.plant_derivative(theta_true, state + h * k3, force)
            state = state + h / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
    return torques
