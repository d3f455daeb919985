"""The ``estimator`` group: the bounded-gain-forgetting composite estimator (SPEC 5.3) of the
adaptive laws (PD has none). The paper gives none of these values."""

from __future__ import annotations

from dataclasses import dataclass

from omegaconf import DictConfig

from prr_experiments.config.keys import Applies, setting, when
from prr_experiments.config.registry import Group, Option, build, calls
from prr_experiments.control import EstimatorSettings

_FILTERED = when("mode", "composite", "oracle")
_ADAPTS = when("mode", "none", other_than=True)
_COULOMB_COLUMNS = Applies(
    lambda node: (
        node.get("mode") != "none"
        and any(str(name).startswith("coulomb_") for name in node.get("estimated"))
    ),
    "a coulomb_i entry in {path}.estimated",
)


@dataclass
class EstimatorConfig:
    """BGF composite estimator (SPEC 5.3); the paper gives none of these values."""

    name: str = "composite"
    # composite | gradient | oracle (simulation only) | none
    mode: str = setting(EstimatorSettings, "mode")
    estimated: list[str] = setting(EstimatorSettings, "estimated", applies=_ADAPTS)
    filter_rate: float = setting(EstimatorSettings, "filter_rate", applies=_FILTERED)  # 1/s
    forgetting: float = setting(EstimatorSettings, "forgetting", applies=_FILTERED)  # 1/s
    # P_kk(0) = rate / rms_k^2 (1/s)
    adaptation_rate: float = setting(EstimatorSettings, "adaptation_rate", applies=_ADAPTS)
    # k_0 = ratio * ||P(0)||
    gain_bound_ratio: float = setting(EstimatorSettings, "gain_bound_ratio", applies=_FILTERED)
    # Explicit diag P(0): 6 values (12 with friction).
    initial_gain: list[float] | None = setting(EstimatorSettings, "initial_gain", applies=_ADAPTS)
    # v_c (m/s) of tanh(v / v_c) in the Coulomb columns, when coulomb_i are estimated
    coulomb_velocity: float = setting(
        EstimatorSettings, "coulomb_velocity", applies=_COULOMB_COLUMNS
    )


GROUP = Group(
    "estimator", "an estimator", {"estimator": Option(EstimatorConfig, calls(EstimatorSettings))}
)


def build_estimator(cfg: DictConfig) -> EstimatorSettings:
    """The estimator of the ``estimator`` group."""
    return build(GROUP, cfg)
