"""Build the model, trajectory, controller and settings from a validated config.

Every value error names its full config key, the value and what is allowed, as
:class:`ConfigError`; the CLI turns it into a clean message and a non-zero exit.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np
from omegaconf import DictConfig, OmegaConf

from prr_experiments import trajectories as tr
from prr_experiments.control import (
    Controller,
    EstimatorSettings,
    adaptive_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.robot import PRRRobot, RobotGeometry, RobotParameters
from prr_experiments.sim import PayloadSettings, RunSetup, SensorSettings, SimSettings

CONTROLLERS = ("as", "adaptive", "pd")
TRAJECTORY_KINDS = ("paper", "paper_eq25_literal", "point_to_point", "circle", "multisine")
PREDICTIONS = ("composite", "oracle", "none")


class ConfigError(ValueError):
    """A config value that is not allowed; the message names key, value and what is allowed."""


def _qualified(group: str, error: Exception) -> ConfigError:
    """Prefix the group to a domain error ``"<name> = <value> is not allowed..."``."""
    message = str(error)
    match = re.match(r"(\w[\w.]*) (=|has)", message)
    if match and not match.group(1).startswith(f"{group}."):
        top = match.group(1).split(".")[0]
        if top not in ("sim", "payload", "estimator", "robot", "trajectory", "controller"):
            message = f"{group}.{message}"
    return ConfigError(message)


def _plain(node):
    return OmegaConf.to_container(node, resolve=True) if isinstance(node, DictConfig) else node


def build_robot(cfg: DictConfig) -> PRRRobot:
    """The plant's nominal model from the ``robot`` group."""
    robot = _plain(cfg)
    try:
        preset = RobotGeometry.default(
            side=robot["side"],
            link_length=robot["link_length"],
            guide_distance=robot["guide_distance"],
            guide_angles_deg=tuple(np.rad2deg(robot["guide_angles"])),
        )
        geometry = RobotGeometry(
            robot["guide_points"] if robot["guide_points"] is not None else preset.guide_points,
            robot["guide_directions"]
            if robot["guide_directions"] is not None
            else preset.guide_directions,
            robot["platform_joints"]
            if robot["platform_joints"] is not None
            else preset.platform_joints,
            robot["link_length"],
            robot["branches"],
            robot["stroke_limits"]
            if robot["stroke_limits"] is not None
            else np.tile([-np.inf, np.inf], (3, 1)),
        )
        inertia_p = robot["platform_inertia"]
        inertia_l = robot["link_inertia"]
        parameters = RobotParameters(
            platform_mass=robot["platform_mass"],
            platform_inertia=robot["platform_mass"] * robot["side"] ** 2 / 12.0
            if inertia_p is None
            else inertia_p,
            link_mass=robot["link_mass"],
            link_inertia=robot["link_mass"] * robot["link_length"] ** 2 / 12.0
            if inertia_l is None
            else inertia_l,
            slider_mass=robot["slider_mass"],
            motor_inertia=robot["motor_inertia"],
            screw_lead=robot["screw_lead"],
            viscous_friction=robot["viscous_friction"],
        )
        return PRRRobot(
            geometry,
            parameters,
            robot["guide_singularity_threshold"],
            robot["platform_singularity_threshold"],
        )
    except ValueError as error:
        raise _qualified("robot", error) from error


def build_payload(cfg: DictConfig) -> PayloadSettings:
    try:
        return PayloadSettings(cfg.mass, cfg.inertia, cfg.step_time)
    except ValueError as error:
        raise _qualified("payload", error) from error


def build_trajectory(cfg: DictConfig):
    """The trajectory of the ``trajectory`` group."""
    kind = cfg.kind
    try:
        if kind == "paper":
            return tr.paper(cfg.speed)
        if kind == "paper_eq25_literal":
            return tr.paper_eq25_literal(cfg.speed)
        if kind == "point_to_point":
            return tr.PointToPoint(
                tuple(cfg.start), tuple(cfg.end), cfg.move_time, cfg.profile, cfg.speed
            )
        if kind == "circle":
            return tr.Circle(
                tuple(cfg.centre),
                cfg.radius,
                cfg.period,
                cfg.orientation,
                cfg.revolutions,
                cfg.ramp_time,
                cfg.speed,
            )
        if kind == "multisine":
            return tr.MultiSine(
                tuple(cfg.multisine_centre),
                tuple(tuple(row) for row in cfg.amplitudes),
                tuple(tuple(row) for row in cfg.harmonics),
                cfg.base_frequency,
                cfg.duration,
                cfg.speed,
            )
    except ValueError as error:
        raise _qualified("trajectory", error) from error
    raise ConfigError(
        f"trajectory.kind = {kind!r} is not allowed; allowed: {list(TRAJECTORY_KINDS)}"
    )


def build_sim(cfg: DictConfig) -> SimSettings:
    sensor = cfg.sensor
    try:
        return SimSettings(
            control_rate=cfg.control_rate,
            substeps=cfg.substeps,
            integrator=cfg.integrator,
            settle_time=cfg.settle_time,
            duration=cfg.duration,
            torque_limit=cfg.torque_limit,
            divergence_speed=cfg.divergence_speed,
            plant=cfg.plant,
            initial_offset=tuple(cfg.initial_offset),
            sensor=SensorSettings(
                sensor.position_noise,
                sensor.velocity_noise,
                sensor.encoder_counts,
                sensor.velocity,
                sensor.seed,
            ),
        )
    except ValueError as error:
        raise _qualified("sim", error) from error


def build_estimator(cfg: DictConfig) -> EstimatorSettings:
    if cfg.prediction not in PREDICTIONS:
        raise ConfigError(
            f"estimator.prediction = {cfg.prediction!r} is not allowed; "
            f"allowed: {list(PREDICTIONS)}"
        )
    if not cfg.adapt:
        mode = "none"
    else:
        mode = {"composite": "composite", "oracle": "oracle", "none": "gradient"}[cfg.prediction]
    try:
        return EstimatorSettings(
            mode=mode,
            estimated=tuple(cfg.estimated),
            filter_rate=cfg.filter_rate,
            forgetting=cfg.forgetting,
            adaptation_rate=cfg.adaptation_rate,
            gain_bound_ratio=cfg.gain_bound_ratio,
            initial_gain=None if cfg.initial_gain is None else tuple(cfg.initial_gain),
        )
    except ValueError as error:
        raise _qualified("estimator", error) from error


def build_controller(
    cfg: DictConfig,
    model: PRRRobot,
    control_rate: float,
    references: np.ndarray,
    true_theta: np.ndarray,
    torque_limit: float | None,
) -> Controller:
    """The controller of the ``controller`` and ``estimator`` groups, on the nominal ``model``."""
    controller = cfg.controller
    name = controller.name
    if name not in CONTROLLERS:
        raise ConfigError(
            f"controller.name = {name!r} is not allowed; allowed: {list(CONTROLLERS)}"
        )
    # Python argument names in the domain errors -> config keys.
    renames = {
        "K_r": "controller.K_r",
        "K_e": "controller.K_e",
        "Gamma": "controller.Gamma",
        "Lambda": "controller.Lambda",
        "K_C": "controller.K_C",
        "K_p": "controller.K_p",
        "K_d": "controller.K_d",
        "control_rate": "sim.control_rate",
        "torque_limit": "sim.torque_limit",
        "variant": "controller.variant",
        "accel_estimate": "controller.accel_estimate",
        "accel_filter_rate": "controller.accel_filter_rate",
    }
    try:
        if name == "pd":
            return pd_controller(
                model,
                control_rate,
                K_p=controller.K_p,
                K_d=controller.K_d,
                feedforward=controller.feedforward,
                torque_limit=torque_limit,
            )
        estimator = build_estimator(cfg.estimator)
        common = dict(
            control_rate=control_rate,
            K_r=controller.K_r,
            K_e=controller.K_e,
            Lambda=controller.Lambda,
            K_C=controller.K_C,
            estimator=estimator,
            references=references,
            true_theta=true_theta if estimator.is_oracle else None,
            torque_limit=torque_limit,
        )
        if name == "adaptive":
            return adaptive_controller(model, **common)
        common["variant"] = controller.variant
        common["accel_estimate"] = controller.accel_estimate
        common["accel_filter_rate"] = controller.accel_filter_rate
        if controller.Gamma <= 0.0 or not math.isfinite(controller.Gamma):
            raise ConfigError(
                f"controller.Gamma = {controller.Gamma!r} is not allowed for controller 'as': "
                "it must be > 0 (Gamma = 0 is controller=adaptive)"
            )
        return as_controller(model, Gamma=controller.Gamma, **common)
    except ConfigError:
        raise
    except ValueError as error:
        message = str(error)
        for python_name, key in renames.items():
            message = re.sub(rf"^{python_name} =", f"{key} =", message)
        raise ConfigError(message) from error


@dataclass
class BuiltExperiment:
    """Everything one run needs, built and checked."""

    robot: PRRRobot
    trajectory: object
    controller: Controller
    settings: SimSettings
    payload: PayloadSettings
    setup: RunSetup
