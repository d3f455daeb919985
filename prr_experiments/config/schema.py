"""Every option's schema, collected from :mod:`prr_experiments.config.groups`, in Hydra's
ConfigStore.

The primary config (``conf/config.yaml``) starts from
:class:`~prr_experiments.config.groups.experiment.ExperimentConfig` (``config_schema``). Each
option's YAML names its schema in its defaults list (``- /schema/controller/pd@_here_``), as in
Hydra's structured-config tutorial, and sets only what differs from it; so
``prr-run controller=pd --cfg job`` shows PD's keys and nothing else, and a key that is not in
the option's schema is refused before anything runs. The defaults are not written in the
schemas: each is read from the Python object the option builds (the factory's signature or the
settings dataclass), so every default lives in one place. All values are SI units (m, rad, kg,
s, N, N*m).

Lists of lists (``robot.guide_points``, ``trajectory.amplitudes``, ...) are typed ``list[Any]``
because OmegaConf refuses integers in nested float lists; their shapes and element types are
checked when they are built.
"""

from __future__ import annotations

from hydra.core.config_store import ConfigStore
from omegaconf import OmegaConf

from prr_experiments.config.groups import GROUPS
from prr_experiments.config.groups.controller import ControllerConfig
from prr_experiments.config.groups.experiment import NODE_SCHEMAS, ExperimentConfig
from prr_experiments.config.groups.trajectory import TrajectoryConfig
from prr_experiments.config.keys import defaults_of

__all__ = [
    "NODE_SCHEMAS",
    "OPTION_SCHEMAS",
    "ControllerConfig",
    "ExperimentConfig",
    "TrajectoryConfig",
    "defaults_of",
    "register_configs",
]

#: The schema of each option of each group (the YAML of option ``o`` in group ``g`` names
#: ``/schema/g/o``). Options a user adds with ``--config-dir`` name one of these.
OPTION_SCHEMAS: dict[str, dict[str, type]] = {
    group.name: {name: option.schema for name, option in group.options.items()} for group in GROUPS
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
