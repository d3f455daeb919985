"""Build a MuJoCo model (MJCF) of a :class:`~prr_experiments.robot.PRRRobot`.

The body tree shares nothing with our derivation but the numbers:

* the platform on slide x, slide y and hinge z joints (``qpos = (x, y, phi)``), with its mass
  (payload included) and inertia at its mass centre;
* each slider on a slide joint along its guide through ``g_i`` (``qpos = rho_i``), its mass as a
  body and the reflected rotor inertia ``J_m (2 pi / l)^2`` as the joint's ``armature``, viscous
  friction as ``damping``, and a motor with ``gear = 2 pi / l`` (``ctrl`` = motor torque, N*m);
* each link on a hinge at its slider (``qpos = beta_i``, the link's angle), mass at its midpoint;
* the loops closed by ``connect`` equality constraints between a site at each link's far end
  and a site at the platform joint ``b_i``.

Gravity and contacts are off (a horizontal planar mechanism).
"""

from __future__ import annotations

import math

import numpy as np

from prr_experiments.robot import PRRRobot

#: Inertia of the sliders (kg m^2): they only translate, but MuJoCo needs a value > 0.
_SLIDER_INERTIA = 1e-6


def _vector(values) -> str:
    return " ".join(f"{float(v):.17g}" for v in values)


def build_mjcf(
    robot: PRRRobot,
    payload_mass: float = 0.0,
    payload_inertia: float = 0.0,
    timestep: float = 1e-4,
    solref: tuple[float, float] = (2e-4, 1.0),
    solimp: tuple[float, float, float] = (0.9999, 0.9999, 0.001),
    integrator: str = "RK4",
) -> str:
    """MJCF text of ``robot`` (plus a payload at the platform centroid)."""
    parameters = robot.parameters
    geometry = robot.geometry
    lengths = geometry.link_lengths
    platform_mass = parameters.platform_mass + payload_mass
    platform_inertia = parameters.platform_inertia + payload_inertia
    armature = parameters.motor_inertia * parameters.transmission_ratio**2
    lines = [
        '<mujoco model="prr">',
        '  <compiler angle="radian" autolimits="true"/>',
        f'  <option timestep="{timestep:.17g}" gravity="0 0 0" integrator="{integrator}">',
        '    <flag contact="disable"/>',
        "  </option>",
        "  <worldbody>",
        '    <body name="platform">',
        '      <joint name="platform_x" type="slide" axis="1 0 0"/>',
        '      <joint name="platform_y" type="slide" axis="0 1 0"/>',
        '      <joint name="platform_phi" type="hinge" axis="0 0 1"/>',
        f'      <inertial pos="0 0 0" mass="{platform_mass:.17g}" '
        # Out-of-plane inertias are never excited by the planar joints; equal values satisfy
        # MuJoCo's triangle inequality.
        f'diaginertia="{_vector([platform_inertia] * 3)}"/>',
    ]
    for leg in range(3):
        joint = geometry.platform_joints[leg]
        lines.append(f'      <site name="platform_joint{leg + 1}" pos="{_vector([*joint, 0.0])}"/>')
    lines.append("    </body>")
    for leg in range(3):
        point = geometry.guide_points[leg]
        direction = geometry.guide_directions[leg]
        length = lengths[leg]
        lines += [
            f'    <body name="slider{leg + 1}" pos="{_vector([*point, 0.0])}">',
            f'      <joint name="slider{leg + 1}" type="slide" axis="{_vector([*direction, 0.0])}" '
            f'armature="{armature:.17g}" damping="{parameters.viscous_friction:.17g}"/>',
            f'      <inertial pos="0 0 0" mass="{parameters.slider_mass:.17g}" '
            f'diaginertia="{_vector([_SLIDER_INERTIA] * 3)}"/>',
            f'      <body name="link{leg + 1}">',
            f'        <joint name="link{leg + 1}" type="hinge" axis="0 0 1"/>',
            f'        <inertial pos="{length / 2:.17g} 0 0" mass="{parameters.link_mass:.17g}" '
            f'diaginertia="{_vector([parameters.link_inertia] * 3)}"/>',
            f'        <site name="link_end{leg + 1}" pos="{length:.17g} 0 0"/>',
            "      </body>",
            "    </body>",
        ]
    lines += ["  </worldbody>", "  <equality>"]
    for leg in range(3):
        lines.append(
            f'    <connect site1="link_end{leg + 1}" site2="platform_joint{leg + 1}" '
            f'solref="{_vector(solref)}" solimp="{_vector(solimp)}"/>'
        )
    lines += ["  </equality>", "  <actuator>"]
    for leg in range(3):
        lines.append(
            f'    <motor name="motor{leg + 1}" joint="slider{leg + 1}" '
            f'gear="{parameters.transmission_ratio:.17g}"/>'
        )
    lines += ["  </actuator>", "</mujoco>"]
    return "\n".join(lines) + "\n"


def joint_state(robot: PRRRobot, pose, pose_rate) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo ``qpos`` and ``qvel`` (9,) of the platform state ``(X, X_dot)``.

    Order: platform x, y, phi, then per leg slider rho_i and link angle beta_i.
    """
    pose = np.asarray(pose, dtype=float)
    pose_rate = np.asarray(pose_rate, dtype=float)
    q = robot.inverse_kinematics(pose, check=False)
    jac = robot.jacobian(pose)
    spin = robot.link_velocity_maps(pose, pose_rate)["spin"]
    geometry = robot.geometry
    cos_phi, sin_phi = math.cos(pose[2]), math.sin(pose[2])
    rotation = np.array([[cos_phi, -sin_phi], [sin_phi, cos_phi]])
    qpos = np.empty(9)
    qvel = np.empty(9)
    qpos[:3] = pose
    qvel[:3] = pose_rate
    for leg in range(3):
        slider = geometry.guide_points[leg] + q[leg] * geometry.guide_directions[leg]
        joint = pose[:2] + rotation @ geometry.platform_joints[leg]
        link = joint - slider
        qpos[3 + 2 * leg] = q[leg]
        qpos[4 + 2 * leg] = math.atan2(link[1], link[0])
        qvel[3 + 2 * leg] = jac[leg] @ pose_rate
        qvel[4 + 2 * leg] = spin[leg] @ pose_rate
    return qpos, qvel
