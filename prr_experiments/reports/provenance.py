"""How a sweep was made, from its own ``.hydra`` files: the command line and the launcher that
a report names in its "Made by" line."""

from __future__ import annotations

import shlex
from dataclasses import dataclass
from pathlib import Path

import yaml

from prr_experiments.reports.jobs import HYDRA, MULTIRUN, SweepDirError, job_dirs


@dataclass(frozen=True)
class SweepProvenance:
    """How a sweep was made.

    Parameters
    ----------
    command : str
        The command line that ran it (``prr-run --multirun <overrides>``, shell-quoted).
    launcher : str
        The launcher chosen (``hydra/launcher``: ``basic``, ``joblib``, ``slurm``, ...).
    """

    command: str
    launcher: str


def _from_hydra_config(config) -> SweepProvenance | None:
    """The provenance in a ``multirun.yaml`` or a job's ``hydra.yaml``, None if it has none."""
    hydra = config.get("hydra", config) if isinstance(config, dict) else None
    try:
        # hydra.mode=MULTIRUN is how Hydra records --multirun itself.
        overrides = [
            *(o for o in hydra["overrides"]["hydra"] if o != "hydra.mode=MULTIRUN"),
            *hydra["overrides"]["task"],
        ]
        launcher = hydra["runtime"]["choices"]["hydra/launcher"]
    except (KeyError, TypeError):
        return None
    if not all(isinstance(o, str) for o in overrides) or not isinstance(launcher, str):
        return None
    return SweepProvenance(shlex.join(["prr-run", "--multirun", *overrides]), launcher)


def read_provenance(sweep_dir: Path) -> SweepProvenance | None:
    """The command line and launcher of a sweep, None if its files do not say.

    Read from ``<sweep_dir>/multirun.yaml`` (the sweep's config as Hydra saved it, with the
    command line's overrides as typed), else from the first job's ``.hydra/hydra.yaml`` (then
    the overrides are that job's, swept values resolved).
    """
    sweep_dir = Path(sweep_dir)
    candidates = [sweep_dir / MULTIRUN]
    try:
        candidates += [path / HYDRA for path in job_dirs(sweep_dir)[:1]]
    except SweepDirError:
        pass
    for path in candidates:
        try:
            config = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (OSError, ValueError, yaml.YAMLError):
            continue
        provenance = _from_hydra_config(config)
        if provenance is not None:
            return provenance
    return None
