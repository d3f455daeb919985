"""Dataclass schemas of every config group, one per option, registered in Hydra's ConfigStore.

The primary config (``conf/config.yaml``) starts from :class:`ExperimentConfig`
(``config_schema``). Each option's YAML names its schema in its defaults list
(``- /schema/controller/pd@_here_``), as in Hydra's structured-config tutorial, and sets only
what differs from it; so ``prr-run controller=pd --cfg job`` shows PD's keys and nothing else,
and a key that is not in the option's schema is refused before anything runs. The default
values are not written here: each is read from the Python object the option builds (the
factory's signature or the settings dataclass), so every default lives in one place. Value
checks happen when the objects are built (:mod:`prr_experiments.config.build`). All values are
SI units (m, rad, kg, s, N, N*m).

Lists of lists (``robot.guide_points``, ``trajectory.amplitudes``, ...) are typed ``list[Any]``
because OmegaConf refuses integers in nested float lists; their shapes and element types are
checked when they are built.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from dataclasses import dataclass, field
from typing import Any

from hydra.core.config_store import ConfigStore
from omegaconf import MISSING, OmegaConf

from prr_experiments import trajectories as tr
from prr_experiments.control import (
    EstimatorSettings,
    adaptive_matched_controller,
    as_controller,
    pd_controller,
)
from prr_experiments.control.model_error import ModelError
from prr_experiments.robot import RobotGeometry, RobotParameters
from prr_experiments.robot.model import PRRRobot
from prr_experiments.sim.effects import ActuatorSettings, DisturbanceSettings, FrictionSettings
from prr_experiments.sim.settings import PayloadSettings, SensorSettings, SimSettings


def defaults_of(source) -> dict[str, Any]:
    """Default values of a dataclass's fields or a function's keyword parameters."""
    if dataclasses.is_dataclass(source):
        out = {}
        for item in dataclasses.fields(source):
            if item.default is not dataclasses.MISSING:
                out[item.name] = item.default
            elif item.default_factory is not dataclasses.MISSING:
                out[item.name] = item.default_factory()
        return out
    return {
        name: parameter.default
        for name, parameter in inspect.signature(source).parameters.items()
        if parameter.default is not inspect.Parameter.empty
    }


def _list(value) -> Any:
    """A dataclass default for a list-valued key (mutable defaults need a factory)."""
    as_list = [list(row) if isinstance(row, tuple | list) else row for row in value]
    return field(default_factory=lambda: [list(r) if isinstance(r, list) else r for r in as_list])


_PARAMETERS = defaults_of(RobotParameters)
_GEOMETRY = defaults_of(RobotGeometry.default)
_ROBOT = defaults_of(PRRRobot)
_PAYLOAD = defaults_of(PayloadSettings)
_PD = defaults_of(pd_controller)
_AS = defaults_of(as_controller)
_MATCHED = defaults_of(adaptive_matched_controller)
_ESTIMATOR = defaults_of(EstimatorSettings)
_SIM = defaults_of(SimSettings)
_SENSOR = defaults_of(SensorSettings)
_POINT_TO_POINT = defaults_of(tr.PointToPoint)
_CIRCLE = defaults_of(tr.Circle)
_MULTISINE = defaults_of(tr.MultiSine)
_FRICTION = defaults_of(FrictionSettings)
_DISTURBANCE = defaults_of(DisturbanceSettings)
_ACTUATOR = defaults_of(ActuatorSettings)
_MISMATCH = defaults_of(ModelError)


@dataclass
class RobotConfig:
    """Geometry (SPEC 3.1) and parameters (paper Table 1; SPEC 3.3 assumptions)."""

    name: str = "prr_default"
    side: float = _GEOMETRY["side"]  # platform side a (m)
    link_length: float = _GEOMETRY["link_length"]  # L (m)
    guide_distance: float = _GEOMETRY["guide_distance"]  # preset: guides' distance (m)
    guide_angles: list[float] = _list(
        [math.radians(angle) for angle in _GEOMETRY["guide_angles_deg"]]
    )  # preset: t_i (rad)
    # Explicit layout (each 3 rows of 2 values, m); null keeps the preset's.
    guide_points: list[Any] | None = None
    guide_directions: list[Any] | None = None
    platform_joints: list[Any] | None = None
    branches: list[float] = _list([1.0, 1.0, 1.0])
    stroke_limits: list[Any] | None = None  # [[min, max]] * 3 (m); null for none
    platform_mass: float = _PARAMETERS["platform_mass"]
    platform_inertia: float | None = None  # null: m_P a^2 / 12 (uniform plate, assumption)
    link_mass: float = _PARAMETERS["link_mass"]
    link_inertia: float | None = None  # null: m L^2 / 12 (slender rod, assumption)
    slider_mass: float = _PARAMETERS["slider_mass"]
    motor_inertia: float = _PARAMETERS["motor_inertia"]
    screw_lead: float = _PARAMETERS["screw_lead"]
    viscous_friction: float = _PARAMETERS["viscous_friction"]
    guide_singularity_threshold: float = _ROBOT["guide_singularity_threshold"]
    platform_singularity_threshold: float = _ROBOT["platform_singularity_threshold"]


@dataclass
class PayloadConfig:
    """A payload at the platform's centroid, in the true plant only."""

    name: str = "none"
    mass: float = _PAYLOAD["mass"]  # kg
    inertia: float = _PAYLOAD["inertia"]  # kg m^2 about the centroid
    step_time: float | None = _PAYLOAD["step_time"]  # s; null: present from the start


# ---------------------------------------------------------------------------- trajectories
@dataclass
class TrajectoryConfig:
    """Base of every trajectory option (SPEC 4)."""

    name: str = MISSING
    speed: float = 1.0  # time scaling: 0.5 runs twice as slowly


@dataclass
class PaperTrajectoryConfig(TrajectoryConfig):
    """The paper's move, 50-degree reading of eq. 25."""

    name: str = "paper"


@dataclass
class PaperLiteralTrajectoryConfig(TrajectoryConfig):
    """Eq. 25 exactly as printed (phi ends at 70 deg)."""

    name: str = "paper_eq25_literal"


@dataclass
class PointToPointConfig(TrajectoryConfig):
    """Rest-to-rest move between two poses (x, y in m, phi in rad)."""

    name: str = "point_to_point"
    start: list[float] = _list(_POINT_TO_POINT["start"])
    end: list[float] = _list(_POINT_TO_POINT["end"])
    move_time: float = _POINT_TO_POINT["move_time"]  # s
    profile: str = _POINT_TO_POINT["profile"]  # sinusoidal (eq. 25) | quintic


@dataclass
class CircleConfig(TrajectoryConfig):
    """The platform centre on a circle, phi fixed, quintic ramps in and out."""

    name: str = "circle"
    centre: list[float] = _list(_CIRCLE["centre"])  # m
    radius: float = _CIRCLE["radius"]  # m
    period: float = _CIRCLE["period"]  # s per revolution at speed 1
    orientation: float = _CIRCLE["orientation"]  # rad
    revolutions: float = _CIRCLE["revolutions"]
    ramp_time: float = _CIRCLE["ramp_time"]  # s


@dataclass
class MultiSineConfig(TrajectoryConfig):
    """A persistently exciting multi-sine about ``centre``."""

    name: str = "multisine"
    centre: list[float] = _list(_MULTISINE["centre"])  # m, m, rad
    amplitudes: list[Any] = _list(_MULTISINE["amplitudes"])  # one list per axis (m, m, rad)
    harmonics: list[Any] = _list(_MULTISINE["harmonics"])  # one list per axis
    base_frequency: float = _MULTISINE["base_frequency"]  # Hz
    duration: float = _MULTISINE["duration_s"]  # s


# ---------------------------------------------------------------------------- controllers
@dataclass
class ControllerConfig:
    """Base of every controller option (SPEC 5)."""

    name: str = MISSING


@dataclass
class ASConfig(ControllerConfig):
    """Adaptive synchronization, paper eqs. 8-15 (gains: the paper's; K_C: identity)."""

    name: str = "as"
    K_r: float = _AS["K_r"]  # N s/m
    K_e: float = _AS["K_e"]  # N/m
    Gamma: float = _AS["Gamma"]  # s; 0 makes it plain adaptive control
    Lambda: float = _AS["Lambda"]  # 1/s
    K_C: float = _AS["K_C"]
    variant: str = _AS["variant"]  # printed | lyapunov
    accel_estimate: str = _AS["accel_estimate"]  # q_ddot in u_dot: desired | filtered_difference
    accel_filter_rate: float = _AS["accel_filter_rate"]  # rad/s, filtered_difference only


@dataclass
class AdaptiveConfig(ControllerConfig):
    """Plain adaptive control: A-S with Gamma = 0 (K_C only scales the logged eps)."""

    name: str = "adaptive"
    K_r: float = _AS["K_r"]
    K_e: float = _AS["K_e"]
    Lambda: float = _AS["Lambda"]
    K_C: float = _AS["K_C"]


@dataclass
class AdaptiveMatchedConfig(ControllerConfig):
    """Plain adaptive control with the e_dot and e gains of the A-S controller of these A-S
    gains: K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C, Lambda' = K_r Lambda / K_r',
    K_e' = K_e (issue 16; the derived gains are in metrics.json as applied_*)."""

    name: str = "adaptive_matched"
    K_r: float = _MATCHED["K_r"]  # N s/m, of the A-S controller matched
    K_e: float = _MATCHED["K_e"]  # N/m
    Gamma: float = _MATCHED["Gamma"]  # s
    Lambda: float = _MATCHED["Lambda"]  # 1/s
    K_C: float = _MATCHED["K_C"]


@dataclass
class PDConfig(ControllerConfig):
    """Joint-space PD with nominal feedforward (our baseline, not the paper's)."""

    name: str = "pd"
    K_p: float = _PD["K_p"]  # N/m
    K_d: float = _PD["K_d"]  # N s/m
    feedforward: bool = _PD["feedforward"]


@dataclass
class EstimatorConfig:
    """BGF composite estimator (SPEC 5.3); the paper gives none of these values."""

    name: str = "composite"
    mode: str = _ESTIMATOR["mode"]  # composite | gradient | oracle (simulation only) | none
    estimated: list[str] = _list(_ESTIMATOR["estimated"])
    filter_rate: float = _ESTIMATOR["filter_rate"]  # lambda_f (1/s)
    forgetting: float = _ESTIMATOR["forgetting"]  # lambda_0 (1/s)
    adaptation_rate: float = _ESTIMATOR["adaptation_rate"]  # P_kk(0) = rate / rms_k^2 (1/s)
    gain_bound_ratio: float = _ESTIMATOR["gain_bound_ratio"]  # k_0 = ratio * ||P(0)||
    initial_gain: list[float] | None = None  # explicit diag P(0): 6 values (12 with friction)
    # v_c (m/s) of tanh(v / v_c) in the Coulomb columns, when coulomb_i are estimated
    coulomb_velocity: float = _ESTIMATOR["coulomb_velocity"]


# ---------------------------------------------------------------------------- plant effects
@dataclass
class FrictionConfig:
    """Base of every friction option (SPEC 13): friction at each slider of the true plant."""

    name: str = MISSING


@dataclass
class NoFrictionConfig(FrictionConfig):
    """The robot's own viscous friction (``robot.viscous_friction``, paper Table 1)."""

    name: str = "none"


@dataclass
class CoulombFrictionConfig(FrictionConfig):
    """Smooth Coulomb plus viscous: ``F_c tanh(v / v_c) + f_v v`` (per leg)."""

    name: str = "coulomb"
    coulomb: list[float] = _list(_FRICTION["coulomb"])  # F_c (N)
    coulomb_velocity: list[float] = _list(_FRICTION["coulomb_velocity"])  # v_c (m/s)
    viscous: list[float] | None = None  # f_v (N s/m); null: robot.viscous_friction


@dataclass
class StribeckFrictionConfig(FrictionConfig):
    """Simscape's translational friction (Stribeck, Coulomb, viscous; per leg)."""

    name: str = "stribeck"
    coulomb: list[float] = _list(_FRICTION["coulomb"])  # F_c (N)
    static: list[float] = _list(_FRICTION["static"])  # F_s (N), the breakaway force
    stribeck_velocity: list[float] = _list(_FRICTION["stribeck_velocity"])  # v_brk (m/s)
    viscous: list[float] | None = None  # f_v (N s/m); null: robot.viscous_friction


@dataclass
class LuGreFrictionConfig(FrictionConfig):
    """LuGre (Canudas de Wit et al. 1995), one bristle state per leg."""

    name: str = "lugre"
    coulomb: list[float] = _list(_FRICTION["coulomb"])  # F_c (N)
    static: list[float] = _list(_FRICTION["static"])  # F_s (N)
    stribeck_velocity: list[float] = _list(_FRICTION["stribeck_velocity"])  # v_s (m/s)
    sigma_0: list[float] = _list(_FRICTION["bristle_stiffness"])  # N/m
    sigma_1: list[float] = _list(_FRICTION["bristle_damping"])  # N s/m
    sigma_2: list[float] = _list([0.4, 0.4, 0.4])  # N s/m, viscous (canonical value)


@dataclass
class DisturbanceConfig:
    """Base of every disturbance option: an external force, held over each control period."""

    name: str = MISSING


@dataclass
class NoDisturbanceConfig(DisturbanceConfig):
    name: str = "none"


@dataclass
class ForceDisturbanceConfig(DisturbanceConfig):
    """What every disturbance has: where, on which legs (or wrench axes), how big, when."""

    target: str = _DISTURBANCE["target"]  # sliders (N along each guide) | platform (wrench)
    legs: list[float] = _list([1.0, 0.0, 0.0])  # scale per leg (platform: F_x, F_y, M_z)
    magnitude: float = 20.0  # N (N*m for M_z); white noise: the standard deviation
    start_time: float = 0.01  # s


@dataclass
class StepDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "step"
    duration: float | None = None  # s; null: to the end of the run


@dataclass
class ImpulseDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "impulse"
    duration: float = 0.001  # s


@dataclass
class PeriodicDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "periodic"
    frequency: float = _DISTURBANCE["frequency"]  # Hz
    phase: float = _DISTURBANCE["phase"]  # rad


@dataclass
class WhiteNoiseDisturbanceConfig(ForceDisturbanceConfig):
    name: str = "white_noise"
    bandwidth: float = _DISTURBANCE["bandwidth"]  # Hz, first-order low-pass corner
    seed: int = _DISTURBANCE["seed"]


@dataclass
class ActuatorConfig:
    """The motors between the torque command and the slider force (SPEC 13)."""

    name: str = "ideal"
    delay_samples: int = _ACTUATOR["delay_samples"]  # whole control periods
    torque_constant_error: list[float] = _list(_ACTUATOR["torque_constant_error"])  # g_i
    torque_noise: float = _ACTUATOR["torque_noise"]  # N*m, standard deviation
    seed: int = _ACTUATOR["seed"]  # of the torque noise


@dataclass
class LagActuatorConfig(ActuatorConfig):
    """First-order torque response ``tau_dot = (tau_cmd - tau) / T_a``."""

    name: str = "lag"
    time_constant: float = 0.0005  # T_a (s)


@dataclass
class MismatchConfig:
    """Base of every model-error option: the controller's model differs from the plant."""

    name: str = MISSING


@dataclass
class NoMismatchConfig(MismatchConfig):
    name: str = "none"


@dataclass
class ParameterMismatchConfig(MismatchConfig):
    """The controller's nominal parameters: the plant's times these factors."""

    name: str = "parameters"
    platform_mass: float = 1.0
    platform_inertia: float = 1.0
    link_mass: float = 1.0
    link_inertia: float = 1.0
    slider_effective_mass: float = 1.0
    viscous_friction: float = 1.0
    random: bool = False  # draw each factor per replicate: times 1 + U(-spread, spread)
    spread: float = _MISMATCH["spread"]
    seed: int = _MISMATCH["seed"]


@dataclass
class CalibrationMismatchConfig(MismatchConfig):
    """The controller's geometry off by calibration errors."""

    name: str = "calibration"
    guide_angle_offsets: list[float] = _list(_MISMATCH["guide_angle_offsets"])  # rad per guide
    link_length_error: float = _MISMATCH["link_length_error"]  # m, added to L
    platform_joint_errors: list[Any] = _list(_MISMATCH["platform_joint_errors"])  # m, 3 x 2
    random: bool = False  # add uniform errors within the spreads, per replicate
    angle_spread: float = _MISMATCH["angle_spread"]  # rad
    length_spread: float = _MISMATCH["length_spread"]  # m
    joint_spread: float = _MISMATCH["joint_spread"]  # m
    seed: int = _MISMATCH["seed"]


@dataclass
class SensorConfig:
    position_noise: float = _SENSOR["position_noise"]  # m
    velocity_noise: float = _SENSOR["velocity_noise"]  # m/s
    encoder_counts: int = _SENSOR["encoder_counts"]  # per motor revolution; 0: none
    velocity: str = _SENSOR["velocity"]  # exact | difference | filtered_difference
    seed: int = _SENSOR["seed"]
    velocity_filter_rate: float = _SENSOR["velocity_filter_rate"]  # rad/s, filtered_difference


@dataclass
class SimConfig:
    """Sampled-data closed loop (SPEC 6)."""

    name: str = "default"
    control_rate: float = _SIM["control_rate"]  # Hz
    max_step: float = _SIM["max_step"]  # s, largest RK4 step; substeps derived from it
    substeps: int | None = _SIM["substeps"]  # RK4 steps per period; null: derived
    integrator: str = _SIM["integrator"]  # rk4 | scipy (adaptive reference, slow)
    settle_time: float = _SIM["settle_time"]  # s after the trajectory's end
    duration: float | None = _SIM["duration"]  # s; overrides trajectory end + settle_time
    torque_limit: float | None = _SIM["torque_limit"]  # N*m
    divergence_speed: float = _SIM["divergence_speed"]  # m/s
    plant: str = _SIM["plant"]  # model (ours) | mujoco (optional extra)
    initial_offset: list[float] = _list(_SIM["initial_offset"])  # m, m, rad
    replicates: int = _SIM["replicates"]  # runs with seeds s .. s+N-1 of every random effect
    threads: int = _SIM["threads"]  # threads running the replicates at once; 1 under joblib/SLURM
    rtol: float = _SIM["rtol"]  # integrator scipy only
    atol: float = _SIM["atol"]  # integrator scipy only
    sensor: SensorConfig = field(default_factory=SensorConfig)


@dataclass
class OutputConfig:
    figures: bool | None = None  # per-run PNG figures; null: on for single runs, off in sweeps
    timeseries: bool = True  # timeseries.parquet
    all_replicates: bool = False  # timeseries of every replicate (a replicate column), not only 0
    animation: bool = False  # mechanism.gif (and .mp4 with ffmpeg): the mechanism doing the move


@dataclass
class ReportConfig:
    """The end-of-sweep report (``prr-report`` builds the same from disk at any time)."""

    enabled: bool = True
    name: str | None = None  # null: sweep-<sweep directory name>
    out_root: str = "reports"


@dataclass
class StudyConfig:
    """Labels of a run inside a study (set by the ``condition`` and ``arm`` presets; the
    reports group and pair runs by them)."""

    condition: str | None = None  # the condition preset's name
    split: str | None = None  # train | held_out
    description: str | None = None  # the condition in words, with its magnitudes
    arm: str | None = None  # the controller arm: controller and gains, e.g. as_paper


@dataclass
class ExperimentConfig:
    """The whole run: one node per config group plus outputs and the sweep objective."""

    robot: RobotConfig = MISSING
    payload: PayloadConfig = MISSING
    trajectory: TrajectoryConfig = MISSING
    controller: ControllerConfig = MISSING
    estimator: EstimatorConfig = MISSING
    sim: SimConfig = MISSING
    friction: FrictionConfig = MISSING
    disturbance: DisturbanceConfig = MISSING
    actuator: ActuatorConfig = MISSING
    mismatch: MismatchConfig = MISSING
    output: OutputConfig = field(default_factory=OutputConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    study: StudyConfig = field(default_factory=StudyConfig)
    experiment_name: str = "paper"
    resume: bool = False  # in a sweep: skip jobs whose metrics.json already exists
    objective: str = "position_err_rms_mm"  # metric returned to sweepers


#: The schema of each option of each group (the YAML of option ``o`` in group ``g`` names
#: ``/schema/g/o``). Options a user adds with ``--config-dir`` name one of these.
OPTION_SCHEMAS: dict[str, dict[str, type]] = {
    "robot": {"prr_default": RobotConfig},
    "payload": {"payload": PayloadConfig},
    "trajectory": {
        "paper": PaperTrajectoryConfig,
        "paper_eq25_literal": PaperLiteralTrajectoryConfig,
        "point_to_point": PointToPointConfig,
        "circle": CircleConfig,
        "multisine": MultiSineConfig,
    },
    "controller": {
        "as": ASConfig,
        "adaptive": AdaptiveConfig,
        "adaptive_matched": AdaptiveMatchedConfig,
        "pd": PDConfig,
    },
    "estimator": {"estimator": EstimatorConfig},
    "sim": {"sim": SimConfig},
    "friction": {
        "none": NoFrictionConfig,
        "coulomb": CoulombFrictionConfig,
        "stribeck": StribeckFrictionConfig,
        "lugre": LuGreFrictionConfig,
    },
    "disturbance": {
        "none": NoDisturbanceConfig,
        "step": StepDisturbanceConfig,
        "impulse": ImpulseDisturbanceConfig,
        "periodic": PeriodicDisturbanceConfig,
        "white_noise": WhiteNoiseDisturbanceConfig,
    },
    "actuator": {"ideal": ActuatorConfig, "lag": LagActuatorConfig},
    "mismatch": {
        "none": NoMismatchConfig,
        "parameters": ParameterMismatchConfig,
        "calibration": CalibrationMismatchConfig,
    },
}

#: Top-level nodes that are not config groups but have a schema of their own.
NODE_SCHEMAS: dict[str, type] = {
    "output": OutputConfig,
    "report": ReportConfig,
    "study": StudyConfig,
}


def _app_config_groups() -> str:
    """``prr-run --help``'s list of groups and their options, without the ``schema/`` groups
    (which options name in their defaults; they are not options to choose)."""
    from hydra.core.global_hydra import GlobalHydra

    hydra = GlobalHydra.instance().hydra
    if hydra is None:
        return ""
    loader = hydra.config_loader
    groups = [
        group
        for group in hydra.list_all_config_groups()
        if not group.startswith(("hydra", "schema"))
    ]
    return "\n".join(
        f"{group}: {', '.join(sorted(loader.get_group_options(group)))}" for group in sorted(groups)
    )


def register_configs() -> None:
    """Register the primary schema as ``config_schema``, every option's schema as
    ``schema/<group>/<option>`` and the help's group lister (idempotent)."""
    OmegaConf.register_new_resolver("prr_config_groups", _app_config_groups, replace=True)
    store = ConfigStore.instance()
    store.store(name="config_schema", node=ExperimentConfig)
    for group, options in OPTION_SCHEMAS.items():
        for option, schema in options.items():
            store.store(group=f"schema/{group}", name=option, node=schema)
