"""The ``tracking`` group: an experiment tracker that every run is also logged to, besides its
own files (README, "Track runs in MLflow"). Only its settings live here; the logging itself is
:mod:`prr_experiments.cli.tracking`'s, since no layer below the command line knows of it."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import MISSING, DictConfig

from prr_experiments.allowed import NotAllowed
from prr_experiments.config.keys import setting
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.config.values import Checked


@dataclass(frozen=True)
class MlflowSettings:
    """Where ``tracking=mlflow`` logs a run.

    Parameters
    ----------
    uri : str or None
        The MLflow tracking URI (``file:/abs/path/mlruns``, ``http://host:5000``, ...); None:
        the environment's ``MLFLOW_TRACKING_URI``, else the file store ``mlruns/`` in the
        working directory.
    experiment : str or None
        The MLflow experiment the runs go to (created if missing); None: the run's
        ``experiment_name``.

    Raises
    ------
    NotAllowed
        If ``uri`` or ``experiment`` is an empty or blank string.
    """

    uri: str | None = None
    experiment: str | None = None

    def __post_init__(self) -> None:
        for key in ("uri", "experiment"):
            value = getattr(self, key)
            if value is not None and not value.strip():
                raise NotAllowed(
                    f"{key} = {value!r} is not allowed: a non-empty string, or null for the default"
                )


@dataclass
class TrackingConfig:
    """Base of every tracking option."""

    name: str = MISSING


@dataclass
class NoTrackingConfig(TrackingConfig):
    """No tracker: a run writes its own files only (and imports no tracker)."""

    name: str = "none"


@dataclass
class MlflowTrackingConfig(TrackingConfig):
    """Every run logged to MLflow (needs the extra ``prr-experiments[tracking]``)."""

    name: str = "mlflow"
    uri: str | None = setting(MlflowSettings, "uri")  # null: MLFLOW_TRACKING_URI, else mlruns/
    experiment: str | None = setting(MlflowSettings, "experiment")  # null: experiment_name


def _no_tracker(values: Checked) -> None:
    return None


GROUP = Group(
    "tracking",
    "an experiment tracker",
    {
        "none": Option(NoTrackingConfig, _no_tracker),
        "mlflow": Option(MlflowTrackingConfig, calls(MlflowSettings)),
    },
)


def build_tracking(cfg: DictConfig) -> MlflowSettings | None:
    """The tracker settings of the ``tracking`` group; None for ``tracking=none``.

    Raises
    ------
    ConfigError
        If the node is not a tracking option's, or a value is not allowed.
    """
    return build(GROUP, cfg)
