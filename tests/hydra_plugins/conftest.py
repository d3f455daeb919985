"""Hydra's own config loader over ``prr-run``'s configs, as ``prr-run --multirun`` sets it up."""

from __future__ import annotations

import pytest
from hydra import initialize_config_module
from hydra.core.global_hydra import GlobalHydra
from hydra.types import RunMode

import prr_experiments.cli.run  # noqa: F401 - registers the configs and plugins, as prr-run


@pytest.fixture(scope="module")
def hydra_loader():
    """Hydra's ``ConfigLoaderImpl`` for ``pkg://prr_experiments.conf``."""
    with initialize_config_module("prr_experiments.conf", version_base="1.3"):
        yield GlobalHydra.instance().config_loader()


def master_config(loader, overrides: list[str]):
    """The sweep's own config (``Hydra.multirun`` composes it so)."""
    return loader.load_configuration("config", list(overrides), run_mode=RunMode.MULTIRUN)
