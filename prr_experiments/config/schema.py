"""Dataclass schemas of every config group, registered in Hydra's ConfigStore.

The primary config (``conf/config.yaml``) starts from :class:`ExperimentConfig`
(``config_schema``), so every group file is merged into a typed node: an unknown key or a value
of the wrong type is rejected by OmegaConf before anything runs. Value checks (positive masses,
gains, ranges) happen when the objects are built (:mod:`prr_experiments.config.build`).
All values are SI units (m, rad, kg, s, N, N*m).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hydra.core.config_store import ConfigStore


@dataclass
class RobotConfig:
    """Geometry (SPEC 3.1) and parameters (paper Table 1; SPEC 3.3 assumptions)."""

    name: str = "prr_default"
    side: float = 0.1  # platform side a (m)
    link_length: float = 0.2  # L (m)
    guide_distance: float = 0.12  # preset: distance of the guides from the origin (m)
    guide_angles: list[float] = field(
        default_factory=lambda: [-1.5707963267948966, 0.5235987755982988, 2.6179938779914944]
    )  # preset: t_i (rad) = -90, 30, 150 deg
    # Explicit layout (each 3 rows of 2 values, m); null keeps the preset's.
    guide_points: list[list[float]] | None = None
    guide_directions: list[list[float]] | None = None
    platform_joints: list[list[float]] | None = None
    branches: list[float] = field(default_factory=lambda: [1.0, 1.0, 1.0])
    stroke_limits: list[list[float]] | None = None  # [[min, max]] * 3 (m); null for none
    platform_mass: float = 2.5
    platform_inertia: float | None = None  # null: m_P a^2 / 12 (uniform plate, assumption)
    link_mass: float = 0.2
    link_inertia: float | None = None  # null: m L^2 / 12 (slender rod, assumption)
    slider_mass: float = 0.2
    motor_inertia: float = 2.0e-5
    screw_lead: float = 0.006
    viscous_friction: float = 1.3e-4
    guide_singularity_threshold: float = 0.05
    platform_singularity_threshold: float = 0.05


@dataclass
class PayloadConfig:
    """A payload at the platform's centroid, in the true plant only."""

    name: str = "none"
    mass: float = 0.0  # kg
    inertia: float = 0.0  # kg m^2 about the centroid
    step_time: float | None = None  # s; null: present from the start


@dataclass
class TrajectoryConfig:
    """Desired platform motion (SPEC 4). ``kind`` picks which of the fields below are used."""

    name: str = "paper"
    kind: str = "paper"  # paper | paper_eq25_literal | point_to_point | circle | multisine
    speed: float = 1.0  # time scaling: 0.5 runs twice as slowly
    # point_to_point
    start: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.17453292519943295])
    end: list[float] = field(default_factory=lambda: [0.02, 0.01, 1.0471975511965976])
    move_time: float = 0.02
    profile: str = "sinusoidal"  # sinusoidal (eq. 25) | quintic
    # circle
    centre: list[float] = field(default_factory=lambda: [0.0, 0.0])
    radius: float = 0.01
    period: float = 0.2
    orientation: float = 0.17453292519943295
    revolutions: float = 2.0
    ramp_time: float = 0.05
    # multisine
    multisine_centre: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.17453292519943295])
    amplitudes: list[list[float]] = field(
        default_factory=lambda: [[0.006, 0.003], [0.006, 0.003], [0.20943951, 0.10471976]]
    )
    harmonics: list[list[float]] = field(
        default_factory=lambda: [[1.0, 3.0], [2.0, 5.0], [1.5, 4.0]]
    )
    base_frequency: float = 2.0
    duration: float = 10.0


@dataclass
class ControllerConfig:
    """One of ``as``, ``adaptive`` (A-S with Gamma = 0) and ``pd`` (SPEC 5)."""

    name: str = "as"
    K_r: float = 18.0  # paper
    K_e: float = 50.4  # paper
    Gamma: float = 1.03  # paper
    Lambda: float = 0.04  # paper
    K_C: float = 1.0  # not in the paper: identity
    variant: str = "printed"  # printed (eqs. 10-12 as printed) | lyapunov (docs/controllers.md)
    accel_estimate: str = "desired"  # q_ddot in u_dot: desired | filtered_difference
    accel_filter_rate: float = 10_000.0  # rad/s, filtered_difference only
    K_p: float = 2.0e5  # pd (N/m)
    K_d: float = 2.0e3  # pd (N s/m)
    feedforward: bool = True  # pd: add the nominal inverse dynamics of the reference


@dataclass
class EstimatorConfig:
    """BGF composite estimator (SPEC 5.3); the paper gives none of these values."""

    name: str = "composite"
    adapt: bool = True  # false: estimator none, theta_hat stays nominal
    prediction: str = "composite"  # composite | oracle (simulation only) | none (gradient)
    estimated: list[str] = field(
        default_factory=lambda: ["platform_mass", "platform_inertia", "slider_effective_mass"]
    )
    filter_rate: float = 100.0  # lambda_f (1/s)
    forgetting: float = 0.5  # lambda_0 (1/s)
    adaptation_rate: float = 20.0  # P_kk(0) = rate / rms_k^2 (1/s)
    gain_bound_ratio: float = 10.0  # k_0 = ratio * ||P(0)||
    initial_gain: list[float] | None = None  # explicit diag P(0), six values


@dataclass
class SensorConfig:
    position_noise: float = 0.0  # m
    velocity_noise: float = 0.0  # m/s
    encoder_counts: int = 0  # per motor revolution; 0: no quantization
    velocity: str = "exact"  # exact | difference
    seed: int = 0


@dataclass
class SimConfig:
    """Sampled-data closed loop (SPEC 6)."""

    name: str = "default"
    control_rate: float = 10_000.0  # Hz
    substeps: int = 10  # RK4 steps per control period
    integrator: str = "rk4"  # rk4 | scipy (adaptive reference, slow)
    settle_time: float = 0.010  # s after the trajectory's end
    duration: float | None = None  # s; overrides trajectory end + settle_time
    torque_limit: float | None = None  # N*m
    divergence_speed: float = 100.0  # m/s
    plant: str = "model"  # model (ours) | mujoco (the same mechanism in MuJoCo; optional extra)
    initial_offset: list[float] = field(default_factory=lambda: [0.0, 0.0, 0.0])  # m, m, rad
    sensor: SensorConfig = field(default_factory=SensorConfig)


@dataclass
class OutputConfig:
    figures: bool | None = None  # per-run PNG figures; null: on for single runs, off in sweeps
    timeseries: bool = True  # timeseries.parquet


@dataclass
class ReportConfig:
    """The end-of-sweep report (``prr-report`` builds the same from disk at any time)."""

    enabled: bool = True
    name: str | None = None  # null: sweep-<sweep directory name>
    out_root: str = "reports"


@dataclass
class ExperimentConfig:
    """The whole run: one node per config group plus outputs and the sweep objective."""

    robot: RobotConfig = field(default_factory=RobotConfig)
    payload: PayloadConfig = field(default_factory=PayloadConfig)
    trajectory: TrajectoryConfig = field(default_factory=TrajectoryConfig)
    controller: ControllerConfig = field(default_factory=ControllerConfig)
    estimator: EstimatorConfig = field(default_factory=EstimatorConfig)
    sim: SimConfig = field(default_factory=SimConfig)
    output: OutputConfig = field(default_factory=OutputConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    experiment_name: str = "paper"
    resume: bool = False  # in a sweep: skip jobs whose metrics.json already exists
    objective: str = "position_err_rms_mm"  # metric returned to sweepers


def register_configs() -> None:
    """Register the schema as ``config_schema`` (idempotent)."""
    ConfigStore.instance().store(name="config_schema", node=ExperimentConfig)
