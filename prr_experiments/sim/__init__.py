"""The sampled-data closed-loop simulator."""

from prr_experiments.sim.result import SimulationResult
from prr_experiments.sim.settings import PayloadSettings, SensorSettings, SimSettings
from prr_experiments.sim.simulate import simulate

__all__ = ["PayloadSettings", "SensorSettings", "SimSettings", "SimulationResult", "simulate"]
