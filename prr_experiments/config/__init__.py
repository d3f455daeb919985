"""Config schemas (Hydra ConfigStore) and the builders that turn a config into objects: one
module per group in :mod:`prr_experiments.config.groups`, on a small generic core (``keys``:
how a key is declared; ``values``: the one value checker; ``registry``: schema -> builder;
``precheck``: unknown and ignored keys; ``schema``: the ConfigStore)."""

from prr_experiments.config.checks import ConfigError
from prr_experiments.config.schema import ExperimentConfig, register_configs

__all__ = ["ConfigError", "ExperimentConfig", "register_configs"]
