"""Build the model, trajectory, controller and settings from a composed config.

Each builder checks its group's keys as the user typed them, inputs before anything derived
from them, and raises :class:`~prr_experiments.config.checks.ConfigError` naming the full key,
the value and what is allowed; the CLI turns it into a clean message and exit status 2.
:func:`check_config` refuses, before anything is built, keys that are not in their option's
schema (``+controller.Kr=5``) and values of keys that do not apply under the other settings.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from omegaconf import DictConfig, OmegaConf

from prr_experiments import trajectories as tr
from prr_experiments.config import schema
from prr_experiments.config.checks import (
    ConfigError,
    choice,
    integer,
    matrix,
    number,
    plain,
    shown,
    unknown_key_message,
    vector,
)
from prr_experiments.control import (
    Controller,
    EstimatorSettings,
    adaptive_controller,
    adaptive_matched_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.control.estimator_settings import ESTIMATOR_MODES
from prr_experiments.control.laws.as_controllers import VARIANTS
from prr_experiments.control.laws.as_printed import ACCEL_ESTIMATES
from prr_experiments.control.model_error import ModelError
from prr_experiments.robot import PARAMETER_NAMES, PRRRobot, RobotGeometry, RobotParameters
from prr_experiments.robot.geometry import ESTIMABLE_PARAMETER_NAMES, FRICTION_PARAMETER_NAMES
from prr_experiments.sim import PayloadSettings, SensorSettings, SimSettings
from prr_experiments.sim.effects import (
    ActuatorSettings,
    DisturbanceSettings,
    FrictionSettings,
    PlantEffects,
)
from prr_experiments.sim.settings import INTEGRATORS, MAX_THREADS, PLANTS, VELOCITY_SOURCES

__all__ = [
    "ConfigError",
    "build_actuator",
    "build_controller",
    "build_disturbance",
    "build_effects",
    "build_estimator",
    "build_friction",
    "build_mismatch",
    "build_payload",
    "build_robot",
    "build_sim",
    "build_trajectory",
    "check_config",
]


def _qualified(group: str, error: Exception) -> ConfigError:
    """A domain object's error (``"<name> = <value> is not allowed..."``) with its group."""
    message = str(error)
    return ConfigError(message if message.startswith(f"{group}.") else f"{group}.{message}")


# ---------------------------------------------------------------------------- robot
def _identical_legs(geometry: RobotGeometry) -> tuple[int, int] | None:
    """A pair of legs with the same guide line, platform joint and assembly (then the direct
    matrix has two equal rows at every pose: a type ii singularity everywhere)."""
    points, directions = geometry.guide_points, geometry.guide_directions
    joints, branches = geometry.platform_joints, geometry.branches
    scale = geometry.link_length
    for i in range(3):
        for j in range(i + 1, 3):
            alignment = float(directions[i] @ directions[j])
            offset = points[j] - points[i]
            same_line = (
                abs(abs(alignment) - 1.0) < 1e-12
                and abs(offset[0] * directions[i][1] - offset[1] * directions[i][0]) < 1e-12 * scale
            )
            same_joint = np.linalg.norm(joints[j] - joints[i]) < 1e-12 * scale
            # Opposite guide directions with opposite branches give the same slider.
            same_branch = branches[j] == branches[i] * np.sign(alignment)
            if same_line and same_joint and same_branch:
                return i, j
    return None


def _geometry_keys(robot: dict) -> str:
    explicit = [k for k in ("guide_points", "guide_directions", "platform_joints") if robot[k]]
    preset = [] if len(explicit) == 3 else ["guide_angles", "guide_distance", "side"]
    return ", ".join(f"robot.{key}" for key in [*explicit, *preset, "branches"])


def build_robot(cfg: DictConfig) -> PRRRobot:
    """The plant's nominal model from the ``robot`` group."""
    robot = plain(cfg)
    side = number("robot.side", robot["side"], 0.0, 10.0, low_open=True, unit="m")
    link_length = number("robot.link_length", robot["link_length"], 0.0, 10.0, True, unit="m")
    guide_distance = number("robot.guide_distance", robot["guide_distance"], 0.0, 10.0, unit="m")
    angles = vector("robot.guide_angles", robot["guide_angles"], 3, "angles (rad)")
    explicit = {
        key: None
        if robot[key] is None
        else matrix(
            f"robot.{key}",
            robot[key],
            3,
            2,
            "numbers (m)" if key != "guide_directions" else "numbers",
        )
        for key in ("guide_points", "guide_directions", "platform_joints")
    }
    branches = vector("robot.branches", robot["branches"], 3, "numbers, each +1 or -1")
    strokes = (
        np.tile([-np.inf, np.inf], (3, 1))
        if robot["stroke_limits"] is None
        else matrix("robot.stroke_limits", robot["stroke_limits"], 3, 2, "numbers [min, max] (m)")
    )
    masses = {
        key: number(f"robot.{key}", robot[key], 0.0, 1e3, low_open=True, unit=unit)
        for key, unit in (("platform_mass", "kg"), ("link_mass", "kg"), ("slider_mass", "kg"))
    }
    screw_lead = number("robot.screw_lead", robot["screw_lead"], 0.0, 1.0, True, unit="m")
    motor_inertia = number("robot.motor_inertia", robot["motor_inertia"], 0.0, 1.0, unit="kg m^2")
    friction = number("robot.viscous_friction", robot["viscous_friction"], 0.0, 1e6, unit="kg/s")
    inertias = {
        key: None
        if robot[key] is None
        else number(f"robot.{key}", robot[key], 0.0, 1e3, low_open=True, unit="kg m^2")
        for key in ("platform_inertia", "link_inertia")
    }
    thresholds = {
        key: number(f"robot.{key}", robot[key], 0.0, 1.0, high_open=True)
        for key in ("guide_singularity_threshold", "platform_singularity_threshold")
    }
    # Derived values only after their inputs passed.
    try:
        preset = RobotGeometry.default(
            side=side,
            link_length=link_length,
            guide_distance=guide_distance,
            guide_angles_deg=tuple(np.rad2deg(angles)),
        )
        geometry = RobotGeometry(
            preset.guide_points if explicit["guide_points"] is None else explicit["guide_points"],
            preset.guide_directions
            if explicit["guide_directions"] is None
            else explicit["guide_directions"],
            preset.platform_joints
            if explicit["platform_joints"] is None
            else explicit["platform_joints"],
            link_length,
            branches,
            strokes,
        )
        parameters = RobotParameters(
            platform_mass=masses["platform_mass"],
            platform_inertia=masses["platform_mass"] * side**2 / 12.0
            if inertias["platform_inertia"] is None
            else inertias["platform_inertia"],
            link_mass=masses["link_mass"],
            link_inertia=masses["link_mass"] * link_length**2 / 12.0
            if inertias["link_inertia"] is None
            else inertias["link_inertia"],
            slider_mass=masses["slider_mass"],
            motor_inertia=motor_inertia,
            screw_lead=screw_lead,
            viscous_friction=friction,
        )
    except ValueError as error:
        raise _qualified("robot", error) from error
    if geometry.platform_radius < 1e-9 * link_length:
        raise ConfigError(
            f"{_geometry_keys(robot)}: the platform joints all sit at the platform's mass "
            "centre, so no slider motion can rotate the platform (singular at every pose); "
            "allowed: platform joints spread around the mass centre"
        )
    twins = _identical_legs(geometry)
    if twins is not None:
        i, j = twins
        values = "; ".join(
            f"robot.{key} = {shown(robot[key])}"
            for key in ("guide_angles", "guide_points", "guide_directions", "platform_joints")
            if key == "guide_angles" or robot[key] is not None
        )
        raise ConfigError(
            f"{_geometry_keys(robot)} are not allowed: legs {i + 1} and {j + 1} are identical "
            "(the same guide line, platform joint and assembly branch), so the platform is at "
            f"a type ii singularity at every pose ({values}); allowed: three distinct legs"
        )
    return PRRRobot(geometry, parameters, *thresholds.values())


def build_payload(cfg: DictConfig) -> PayloadSettings:
    mass = number("payload.mass", cfg.mass, 0.0, 100.0, unit="kg")
    inertia = number("payload.inertia", cfg.inertia, 0.0, 10.0, unit="kg m^2")
    step_time = (
        None
        if cfg.step_time is None
        else number("payload.step_time", cfg.step_time, 0.0, 1e4, unit="s")
    )
    return PayloadSettings(mass, inertia, step_time)


# ---------------------------------------------------------------------------- trajectory
def build_trajectory(cfg: DictConfig):
    """The trajectory of the ``trajectory`` group (its kind is its schema)."""
    kind = OmegaConf.get_type(cfg)
    speed = number("trajectory.speed", cfg.speed, 0.0, 100.0, low_open=True)
    try:
        if issubclass(kind, schema.PaperTrajectoryConfig):
            return tr.paper(speed)
        if issubclass(kind, schema.PaperLiteralTrajectoryConfig):
            return tr.paper_eq25_literal(speed)
        if issubclass(kind, schema.PointToPointConfig):
            return tr.PointToPoint(
                tuple(vector("trajectory.start", cfg.start, 3, "numbers (m, m, rad)").tolist()),
                tuple(vector("trajectory.end", cfg.end, 3, "numbers (m, m, rad)").tolist()),
                number("trajectory.move_time", cfg.move_time, 0.0, 1e4, True, unit="s"),
                choice("trajectory.profile", cfg.profile, ("sinusoidal", "quintic")),
                speed,
            )
        if issubclass(kind, schema.CircleConfig):
            return tr.Circle(
                tuple(vector("trajectory.centre", cfg.centre, 2, "numbers (m)").tolist()),
                number("trajectory.radius", cfg.radius, 0.0, 1.0, True, unit="m"),
                number("trajectory.period", cfg.period, 0.0, 1e4, True, unit="s"),
                number("trajectory.orientation", cfg.orientation, unit="rad"),
                number("trajectory.revolutions", cfg.revolutions, 0.0, 1e4, True),
                number("trajectory.ramp_time", cfg.ramp_time, 0.0, 1e4, True, unit="s"),
                speed,
            )
        if issubclass(kind, schema.MultiSineConfig):
            amplitudes = matrix("trajectory.amplitudes", cfg.amplitudes, 3, None, "amplitudes")
            harmonics = matrix(
                "trajectory.harmonics", cfg.harmonics, 3, amplitudes.shape[1], "harmonics"
            )
            if np.any(harmonics <= 0):
                raise ConfigError(
                    f"trajectory.harmonics = {shown(cfg.harmonics)} is not allowed: each > 0"
                )
            return tr.MultiSine(
                tuple(vector("trajectory.centre", cfg.centre, 3, "numbers (m, m, rad)").tolist()),
                tuple(tuple(row) for row in amplitudes.tolist()),
                tuple(tuple(row) for row in harmonics.tolist()),
                number("trajectory.base_frequency", cfg.base_frequency, 0.0, 1e3, True, unit="Hz"),
                number("trajectory.duration", cfg.duration, 0.0, 1e4, True, unit="s"),
                speed,
            )
    except ConfigError:
        raise
    except ValueError as error:
        raise _qualified("trajectory", error) from error
    raise ConfigError(
        f"trajectory {cfg.name!r} has the schema {kind.__name__}, which is not a trajectory; "
        f"allowed: {list(schema.OPTION_SCHEMAS['trajectory'])}"
    )


# ---------------------------------------------------------------------------- sim
def build_sim(cfg: DictConfig) -> SimSettings:
    sensor = cfg.sensor
    sensor_settings = SensorSettings(
        number("sim.sensor.position_noise", sensor.position_noise, 0.0, 1e-2, unit="m"),
        number("sim.sensor.velocity_noise", sensor.velocity_noise, 0.0, 10.0, unit="m/s"),
        integer("sim.sensor.encoder_counts", sensor.encoder_counts, 0, 10**9, "per revolution"),
        choice("sim.sensor.velocity", sensor.velocity, VELOCITY_SOURCES),
        integer("sim.sensor.seed", sensor.seed, 0, 2**62),
        number(
            "sim.sensor.velocity_filter_rate",
            sensor.velocity_filter_rate,
            0.0,
            1e7,
            low_open=True,
            unit="rad/s",
        ),
    )
    try:
        return SimSettings(
            control_rate=number(
                "sim.control_rate", cfg.control_rate, 10.0, 1e6, low_open=True, unit="Hz"
            ),
            max_step=number("sim.max_step", cfg.max_step, 1e-8, 1e-2, low_open=True, unit="s"),
            substeps=None
            if cfg.substeps is None
            else integer("sim.substeps", cfg.substeps, 1, 1000),
            integrator=choice("sim.integrator", cfg.integrator, INTEGRATORS),
            settle_time=number("sim.settle_time", cfg.settle_time, 0.0, 1e4, unit="s"),
            duration=None
            if cfg.duration is None
            else number("sim.duration", cfg.duration, 0.0, 1e4, low_open=True, unit="s"),
            torque_limit=None
            if cfg.torque_limit is None
            else number("sim.torque_limit", cfg.torque_limit, 0.0, 1e4, True, unit="N*m"),
            rtol=number("sim.rtol", cfg.rtol, 1e-14, 1e-2),
            atol=number("sim.atol", cfg.atol, 1e-16, 1e-2),
            divergence_speed=number(
                "sim.divergence_speed", cfg.divergence_speed, 0.0, 1e6, True, unit="m/s"
            ),
            plant=choice("sim.plant", cfg.plant, PLANTS),
            initial_offset=tuple(
                vector("sim.initial_offset", cfg.initial_offset, 3, "numbers (m, m, rad)").tolist()
            ),
            sensor=sensor_settings,
            replicates=integer("sim.replicates", cfg.replicates, 1, 10_000),
            threads=integer("sim.threads", cfg.threads, 1, MAX_THREADS),
        )
    except ValueError as error:
        raise _qualified("sim", error) from error


# ---------------------------------------------------------------------------- plant effects
def _per_leg(key: str, value, low: float = 0.0, strict: bool = False, unit: str = "") -> tuple:
    values = vector(key, value, 3, f"numbers (one per leg{', ' + unit if unit else ''})")
    if np.any(values <= low if strict else values < low):
        relation = ">" if strict else ">="
        raise ConfigError(
            f"{key} = {shown(value)} is not allowed: three finite numbers {relation} {low:g}"
            + (f" ({unit})" if unit else "")
        )
    return tuple(values.tolist())


def build_friction(cfg: DictConfig) -> FrictionSettings:
    """The friction of the ``friction`` group (its law is its schema)."""
    kind = OmegaConf.get_type(cfg)
    if issubclass(kind, schema.NoFrictionConfig):
        return FrictionSettings()
    coulomb = _per_leg("friction.coulomb", cfg.coulomb, unit="N")
    values: dict = {"coulomb": coulomb}
    try:
        if issubclass(kind, schema.CoulombFrictionConfig):
            values["law"] = "coulomb"
            values["coulomb_velocity"] = _per_leg(
                "friction.coulomb_velocity", cfg.coulomb_velocity, strict=True, unit="m/s"
            )
        else:
            values["static"] = _per_leg("friction.static", cfg.static, unit="N")
            values["stribeck_velocity"] = _per_leg(
                "friction.stribeck_velocity", cfg.stribeck_velocity, strict=True, unit="m/s"
            )
        if issubclass(kind, schema.StribeckFrictionConfig):
            values["law"] = "stribeck"
        if issubclass(kind, schema.LuGreFrictionConfig):
            values["law"] = "lugre"
            values["bristle_stiffness"] = _per_leg(
                "friction.sigma_0", cfg.sigma_0, strict=True, unit="N/m"
            )
            values["bristle_damping"] = _per_leg("friction.sigma_1", cfg.sigma_1, unit="N s/m")
            values["viscous"] = _per_leg("friction.sigma_2", cfg.sigma_2, unit="N s/m")
        elif cfg.viscous is not None:
            values["viscous"] = _per_leg("friction.viscous", cfg.viscous, unit="N s/m")
        if "law" not in values:
            raise ConfigError(
                f"friction {cfg.name!r} has the schema {kind.__name__}, which is not a friction "
                f"law; allowed: {list(schema.OPTION_SCHEMAS['friction'])}"
            )
        return FrictionSettings(**values)
    except ConfigError:
        raise
    except ValueError as error:
        raise _qualified("friction", error) from error


def build_disturbance(cfg: DictConfig) -> DisturbanceSettings:
    """The disturbance of the ``disturbance`` group (its kind is its schema)."""
    kind = OmegaConf.get_type(cfg)
    if issubclass(kind, schema.NoDisturbanceConfig):
        return DisturbanceSettings()
    names = {
        schema.StepDisturbanceConfig: "step",
        schema.ImpulseDisturbanceConfig: "impulse",
        schema.PeriodicDisturbanceConfig: "periodic",
        schema.WhiteNoiseDisturbanceConfig: "white_noise",
    }
    name = next((value for base, value in names.items() if issubclass(kind, base)), None)
    if name is None:
        raise ConfigError(
            f"disturbance {cfg.name!r} has the schema {kind.__name__}, which is not a "
            f"disturbance; allowed: {list(schema.OPTION_SCHEMAS['disturbance'])}"
        )
    values = {
        "kind": name,
        "target": choice("disturbance.target", cfg.target, ("sliders", "platform")),
        "legs": tuple(vector("disturbance.legs", cfg.legs, 3, "scales (one per leg)").tolist()),
        "magnitude": number("disturbance.magnitude", cfg.magnitude, -1e6, 1e6, unit="N"),
        "start_time": number("disturbance.start_time", cfg.start_time, 0.0, 1e4, unit="s"),
    }
    if "duration" in cfg and cfg.duration is not None:
        values["duration"] = number(
            "disturbance.duration", cfg.duration, 0.0, 1e4, low_open=True, unit="s"
        )
    if name == "periodic":
        values["frequency"] = number(
            "disturbance.frequency", cfg.frequency, 0.0, 1e5, low_open=True, unit="Hz"
        )
        values["phase"] = number("disturbance.phase", cfg.phase, -1e3, 1e3, unit="rad")
    if name == "white_noise":
        values["bandwidth"] = number(
            "disturbance.bandwidth", cfg.bandwidth, 0.0, 1e6, low_open=True, unit="Hz"
        )
        values["seed"] = integer("disturbance.seed", cfg.seed, 0, 2**62)
    try:
        return DisturbanceSettings(**values)
    except ValueError as error:
        raise _qualified("disturbance", error) from error


def build_actuator(cfg: DictConfig) -> ActuatorSettings:
    """The actuators of the ``actuator`` group."""
    errors = vector("actuator.torque_constant_error", cfg.torque_constant_error, 3, "numbers > -1")
    if np.any(errors <= -1.0):
        raise ConfigError(
            f"actuator.torque_constant_error = {shown(cfg.torque_constant_error)} is not "
            "allowed: three numbers > -1 (motor i gives (1 + g_i) times the command)"
        )
    time_constant = 0.0
    if issubclass(OmegaConf.get_type(cfg), schema.LagActuatorConfig):
        time_constant = number(
            "actuator.time_constant", cfg.time_constant, 0.0, 10.0, low_open=True, unit="s"
        )
    try:
        return ActuatorSettings(
            time_constant=time_constant,
            delay_samples=integer("actuator.delay_samples", cfg.delay_samples, 0, 1000),
            torque_constant_error=tuple(errors.tolist()),
            torque_noise=number("actuator.torque_noise", cfg.torque_noise, 0.0, 1e3, unit="N*m"),
            seed=integer("actuator.seed", cfg.seed, 0, 2**62),
        )
    except ValueError as error:
        raise _qualified("actuator", error) from error


def build_effects(cfg: DictConfig) -> PlantEffects:
    """The true plant's real-world effects (``friction``, ``disturbance``, ``actuator``)."""
    return PlantEffects(
        friction=build_friction(cfg.friction),
        disturbance=build_disturbance(cfg.disturbance),
        actuator=build_actuator(cfg.actuator),
    )


def build_mismatch(cfg: DictConfig) -> ModelError:
    """The controller's model error (the ``mismatch`` group; its kind is its schema)."""
    kind = OmegaConf.get_type(cfg)
    if issubclass(kind, schema.NoMismatchConfig):
        return ModelError()
    try:
        if issubclass(kind, schema.ParameterMismatchConfig):
            factors = tuple(
                number(f"mismatch.{name}", cfg[name], 0.0, 100.0, low_open=True)
                for name in PARAMETER_NAMES
            )
            return ModelError(
                kind="parameters",
                factors=factors,
                random=bool(cfg.random),
                spread=number("mismatch.spread", cfg.spread, 0.0, 1.0, high_open=True),
                seed=integer("mismatch.seed", cfg.seed, 0, 2**62),
            )
        if issubclass(kind, schema.CalibrationMismatchConfig):
            return ModelError(
                kind="calibration",
                guide_angle_offsets=tuple(
                    vector(
                        "mismatch.guide_angle_offsets", cfg.guide_angle_offsets, 3, "angles (rad)"
                    ).tolist()
                ),
                link_length_error=number(
                    "mismatch.link_length_error", cfg.link_length_error, -1.0, 1.0, unit="m"
                ),
                platform_joint_errors=tuple(
                    map(
                        tuple,
                        matrix(
                            "mismatch.platform_joint_errors",
                            cfg.platform_joint_errors,
                            3,
                            2,
                            "numbers (m)",
                        ).tolist(),
                    )
                ),
                random=bool(cfg.random),
                angle_spread=number(
                    "mismatch.angle_spread", cfg.angle_spread, 0.0, 1.0, unit="rad"
                ),
                length_spread=number(
                    "mismatch.length_spread", cfg.length_spread, 0.0, 0.1, unit="m"
                ),
                joint_spread=number("mismatch.joint_spread", cfg.joint_spread, 0.0, 0.1, unit="m"),
                seed=integer("mismatch.seed", cfg.seed, 0, 2**62),
            )
    except ConfigError:
        raise
    except ValueError as error:
        raise _qualified("mismatch", error) from error
    raise ConfigError(
        f"mismatch {cfg.name!r} has the schema {kind.__name__}, which is not a model error; "
        f"allowed: {list(schema.OPTION_SCHEMAS['mismatch'])}"
    )


# ---------------------------------------------------------------------------- controller
def build_estimator(cfg: DictConfig) -> EstimatorSettings:
    mode = choice("estimator.mode", cfg.mode, list(ESTIMATOR_MODES))
    estimated = plain(cfg.estimated)
    if not isinstance(estimated, list) or not estimated:
        raise ConfigError(
            f"estimator.estimated = {shown(cfg.estimated)} is not allowed: a non-empty list of "
            f"names from {list(ESTIMABLE_PARAMETER_NAMES)}"
        )
    initial_gain = None
    count = 12 if any(str(name) in FRICTION_PARAMETER_NAMES for name in estimated) else 6
    if cfg.initial_gain is not None:
        initial_gain = tuple(vector("estimator.initial_gain", cfg.initial_gain, count).tolist())
    try:
        return EstimatorSettings(
            mode=mode,
            estimated=tuple(estimated),
            filter_rate=number(
                "estimator.filter_rate", cfg.filter_rate, 0.0, 1e6, True, unit="1/s"
            ),
            forgetting=number("estimator.forgetting", cfg.forgetting, 0.0, 1e4, unit="1/s"),
            adaptation_rate=number(
                "estimator.adaptation_rate", cfg.adaptation_rate, 0.0, 1e6, True, unit="1/s"
            ),
            gain_bound_ratio=number(
                "estimator.gain_bound_ratio", cfg.gain_bound_ratio, 1.0, 1e12, low_open=True
            ),
            initial_gain=initial_gain,
            coulomb_velocity=number(
                "estimator.coulomb_velocity", cfg.coulomb_velocity, 0.0, 10.0, True, unit="m/s"
            ),
        )
    except ValueError as error:
        raise _qualified("estimator", error) from error


def _gain(key: str, value, unit: str, allow_zero: bool = False) -> float:
    return number(f"controller.{key}", value, 0.0, 1e12, low_open=not allow_zero, unit=unit)


def build_controller(
    cfg: DictConfig,
    model: PRRRobot,
    control_rate: float,
    references: np.ndarray | None,
    true_theta: np.ndarray,
    torque_limit: float | None,
    theta_nominal: np.ndarray | None = None,
) -> Controller:
    """The controller of the ``controller`` (and ``estimator``) group, on its ``model`` of the
    robot with its ``theta_nominal`` (default ``model.theta``); its kind is its schema
    (:class:`~prr_experiments.config.schema.ASConfig`, ...)."""
    controller = cfg.controller
    kind = OmegaConf.get_type(controller)
    if issubclass(kind, schema.PDConfig):
        return pd_controller(
            model,
            control_rate,
            K_p=_gain("K_p", controller.K_p, "N/m"),
            K_d=_gain("K_d", controller.K_d, "N s/m"),
            feedforward=controller.feedforward,
            torque_limit=torque_limit,
            theta_nominal=theta_nominal,
        )
    if not issubclass(kind, schema.ASConfig | schema.AdaptiveConfig | schema.AdaptiveMatchedConfig):
        raise ConfigError(
            f"controller {controller.name!r} has the schema {kind.__name__}, which is not a "
            f"controller; allowed: {list(schema.OPTION_SCHEMAS['controller'])}"
        )
    estimator = build_estimator(cfg.estimator)
    common = dict(
        control_rate=control_rate,
        K_r=_gain("K_r", controller.K_r, "N s/m"),
        K_e=_gain("K_e", controller.K_e, "N/m"),
        Lambda=_gain("Lambda", controller.Lambda, "1/s"),
        K_C=_gain("K_C", controller.K_C, ""),
        estimator=estimator,
        references=references,
        true_theta=true_theta if estimator.is_oracle else None,
        torque_limit=torque_limit,
        theta_nominal=theta_nominal,
    )
    if issubclass(kind, schema.AdaptiveConfig):
        return adaptive_controller(model, **common)
    if issubclass(kind, schema.AdaptiveMatchedConfig):
        # The A-S gains it is matched to; the matched K_r' and Lambda' are derived from them.
        return adaptive_matched_controller(
            model, Gamma=_gain("Gamma", controller.Gamma, "s", allow_zero=True), **common
        )
    return as_controller(
        model,
        Gamma=_gain("Gamma", controller.Gamma, "s", allow_zero=True),
        variant=choice("controller.variant", controller.variant, VARIANTS),
        accel_estimate=choice(
            "controller.accel_estimate", controller.accel_estimate, list(ACCEL_ESTIMATES)
        ),
        accel_filter_rate=_gain("accel_filter_rate", controller.accel_filter_rate, "rad/s"),
        **common,
    )


# ---------------------------------------------------------------------------- whole config
def _unknown_keys(node: DictConfig, path: str, where: str) -> None:
    """Refuse keys of ``node`` that its schema does not have (they came in with ``+``)."""
    schema_type = OmegaConf.get_type(node)
    if schema_type is None or schema_type is dict:
        return
    valid = [f.name for f in dataclasses.fields(schema_type)]
    for key in node:
        if key not in valid:
            raise ConfigError(unknown_key_message(f"{path}.{key}", valid, where))
        child = node._get_node(key)
        if isinstance(child, DictConfig):
            _unknown_keys(child, f"{path}.{key}", f"{where} ({path}.{key})")


#: Keys that apply only under a condition on the other settings:
#: key -> (predicate of the config, words for the condition).
CONDITIONAL_KEYS = {
    "sim.rtol": (lambda c: c.sim.integrator == "scipy", "sim.integrator = 'scipy'"),
    "sim.atol": (lambda c: c.sim.integrator == "scipy", "sim.integrator = 'scipy'"),
    "sim.substeps": (
        lambda c: c.sim.integrator == "rk4" and c.sim.plant == "model",
        "sim.integrator = 'rk4' and sim.plant = 'model'",
    ),
    "sim.max_step": (
        lambda c: c.sim.integrator == "rk4" and c.sim.plant == "model",
        "sim.integrator = 'rk4' and sim.plant = 'model'",
    ),
    "sim.integrator": (lambda c: c.sim.plant == "model", "sim.plant = 'model'"),
    "sim.sensor.velocity_noise": (
        lambda c: c.sim.sensor.velocity == "exact",
        "sim.sensor.velocity = 'exact'",
    ),
    "sim.sensor.velocity_filter_rate": (
        lambda c: c.sim.sensor.velocity == "filtered_difference",
        "sim.sensor.velocity = 'filtered_difference'",
    ),
    **{
        f"mismatch.{key}": (lambda c: bool(c.mismatch.get("random")), "mismatch.random = true")
        for key in ("spread", "angle_spread", "length_spread", "joint_spread", "seed")
    },
    "controller.accel_estimate": (
        lambda c: c.controller.get("variant") == "printed",
        "controller.variant = 'printed'",
    ),
    "controller.accel_filter_rate": (
        lambda c: c.controller.get("accel_estimate") == "filtered_difference",
        "controller.accel_estimate = 'filtered_difference'",
    ),
    **{
        f"estimator.{key}": (
            lambda c: c.estimator.mode in ("composite", "oracle"),
            "estimator.mode = 'composite' or 'oracle'",
        )
        for key in ("filter_rate", "forgetting", "gain_bound_ratio")
    },
    **{
        f"estimator.{key}": (
            lambda c: c.estimator.mode != "none",
            "estimator.mode other than 'none'",
        )
        for key in ("estimated", "adaptation_rate", "initial_gain")
    },
    "estimator.coulomb_velocity": (
        lambda c: (
            c.estimator.mode != "none"
            and any(str(name).startswith("coulomb_") for name in c.estimator.estimated)
        ),
        "a coulomb_i entry in estimator.estimated",
    ),
}


def _inapplicable(cfg: DictConfig) -> None:
    """Refuse a value set for a key that the other settings make irrelevant (it would be
    silently ignored)."""
    for key, (applies, condition) in CONDITIONAL_KEYS.items():
        value = OmegaConf.select(cfg, key, default=None)
        parent, _, leaf = key.rpartition(".")
        node = OmegaConf.select(cfg, parent)
        if value is None or not isinstance(node, DictConfig) or leaf not in node:
            continue
        default = schema.defaults_of(OmegaConf.get_type(node)).get(leaf)
        if plain(value) == (list(default) if isinstance(default, tuple) else default):
            continue
        if not applies(cfg):
            raise ConfigError(
                f"{key} = {shown(value)} is not allowed here: it applies only with "
                f"{condition}, so this run would ignore it"
            )


def check_config(cfg: DictConfig) -> None:
    """Refuse unknown keys and values that would be ignored, before anything is built."""
    for group in schema.OPTION_SCHEMAS:
        node = cfg.get(group)
        if isinstance(node, DictConfig):
            _unknown_keys(node, group, f"{group} {node.get('name', '?')!r}")
    for name in schema.NODE_SCHEMAS:
        node = cfg.get(name)
        if isinstance(node, DictConfig):
            _unknown_keys(node, name, name)
    valid_top = [f.name for f in dataclasses.fields(schema.ExperimentConfig)]
    for key in cfg:
        if key != "hydra" and key not in valid_top:
            raise ConfigError(unknown_key_message(key, valid_top, "the config"))
    _inapplicable(cfg)
