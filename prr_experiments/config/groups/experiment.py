"""The top-level schema: one node per config group, plus the outputs, the end-of-sweep
report, a study's labels and the sweep objective."""

from __future__ import annotations

from dataclasses import dataclass, field

from omegaconf import MISSING

from prr_experiments.config.groups.actuator import ActuatorConfig
from prr_experiments.config.groups.controller import ControllerConfig
from prr_experiments.config.groups.disturbance import DisturbanceConfig
from prr_experiments.config.groups.estimator import EstimatorConfig
from prr_experiments.config.groups.friction import FrictionConfig
from prr_experiments.config.groups.mismatch import MismatchConfig
from prr_experiments.config.groups.payload import PayloadConfig
from prr_experiments.config.groups.population import PopulationConfig
from prr_experiments.config.groups.robot import RobotConfig
from prr_experiments.config.groups.sim import SimConfig
from prr_experiments.config.groups.tracking import TrackingConfig
from prr_experiments.config.groups.trajectory import TrajectoryConfig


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
    population: PopulationConfig = MISSING
    tracking: TrackingConfig = MISSING  # an experiment tracker each run is also logged to
    output: OutputConfig = field(default_factory=OutputConfig)
    report: ReportConfig = field(default_factory=ReportConfig)
    study: StudyConfig = field(default_factory=StudyConfig)
    experiment_name: str = "paper"
    resume: bool = False  # in a sweep: skip jobs whose metrics.json already exists
    objective: str = "position_err_rms_mm"  # metric returned to sweepers


#: Top-level nodes that are not config groups but have a schema of their own.
NODE_SCHEMAS: dict[str, type] = {
    "output": OutputConfig,
    "report": ReportConfig,
    "study": StudyConfig,
}
