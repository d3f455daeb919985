"""Config schemas (Hydra ConfigStore) and the builders that turn a config into objects."""

from prr_experiments.config.build import ConfigError
from prr_experiments.config.schema import ExperimentConfig, register_configs

__all__ = ["ConfigError", "ExperimentConfig", "register_configs"]
