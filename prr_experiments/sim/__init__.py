"""The sampled-data closed-loop simulator.

Friendly layer: :func:`simulate` (= :func:`execute` of :func:`prepare_run`), the settings
dataclasses and :class:`SimulationResult`. Compiled layer: the records of
:mod:`~prr_experiments.sim.records` and the loop of :mod:`~prr_experiments.sim.loop`; the
Python-stepped plants (scipy, MuJoCo) in :mod:`~prr_experiments.sim.stepped_plants`.
"""

from prr_experiments.sim.population import PopulationSettings
from prr_experiments.sim.result import SimulationResult
from prr_experiments.sim.settings import PayloadSettings, SensorSettings, SimSettings
from prr_experiments.sim.setup import (
    RunSetup,
    RunSetupError,
    prepare_run,
    reference_samples,
    sample_times,
)
from prr_experiments.sim.simulate import execute, execute_replicates, simulate

__all__ = [
    "PayloadSettings",
    "PopulationSettings",
    "RunSetup",
    "RunSetupError",
    "SensorSettings",
    "SimSettings",
    "SimulationResult",
    "execute",
    "execute_replicates",
    "prepare_run",
    "reference_samples",
    "sample_times",
    "simulate",
]
