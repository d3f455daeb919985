"""How much of a ``prr-tune`` trial is not simulation (issue 23's
``tune_trial_overhead_fraction``, for ``prr-bench``).

A trial's wall time is Optuna's (from its start to its completion in the storage: sampling,
the copies of the compositions, building each run, the metrics, the storage's writes); its
simulations' time is what :func:`~prr_experiments.tuning.runs.run_condition` measures around
the compiled loop. The study is a real one, in SQLite storage as ``prr-tune`` keeps it, on the
training conditions of an experiment preset normalized by the default reference.
"""

from __future__ import annotations

import math
import tempfile
from dataclasses import dataclass
from pathlib import Path

import optuna

from prr_experiments.tuning.conditions import preset_conditions
from prr_experiments.tuning.study import DEFAULT_REFERENCE, TuningSpec, open_study


@dataclass(frozen=True)
class TrialOverhead:
    """The timed trials of :func:`trial_overhead`.

    Parameters
    ----------
    trial_s : list of float
        Each trial's wall time (s).
    simulation_s : list of float
        The wall time of each trial's simulations (s).
    """

    trial_s: list[float]
    simulation_s: list[float]

    @property
    def fraction(self) -> float:
        """``(trial wall time - its simulations' time) / trial wall time``, over all trials."""
        return (sum(self.trial_s) - sum(self.simulation_s)) / sum(self.trial_s)


def trial_overhead(
    controller: str = "as", experiment: str = "robustness_train", trials: int = 5, seed: int = 7
) -> TrialOverhead:
    """Time ``trials`` trials of tuning ``controller`` on the conditions of ``experiment``.

    The reference errors and a first trial (the default gains, which compile the numeric core
    in a cold cache) run before and are not timed.

    Parameters
    ----------
    controller : str
        The tuned controller.
    experiment : str
        An experiment preset that lists training conditions (``prr-tune --experiment``).
    trials : int
        Timed trials (at least 1).
    seed : int
        The sampler's seed.
    """
    if trials < 1:
        raise ValueError(f"trials = {trials!r} is not allowed: at least 1")
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    spec = TuningSpec(
        controller,
        preset_conditions(experiment),
        torque_limit=math.inf,
        reference=list(DEFAULT_REFERENCE),
        label=experiment,
    )
    with tempfile.TemporaryDirectory(prefix="prr-tune-overhead-") as folder:
        storage = f"sqlite:///{Path(folder) / 'study.db'}"
        study, objective = open_study(spec, storage, "overhead", seed)
        study.optimize(objective, n_trials=1)
        study.optimize(objective, n_trials=trials)
        timed = study.trials[-trials:]
        return TrialOverhead(
            [trial.duration.total_seconds() for trial in timed],
            [objective.simulation_s[trial.number] for trial in timed],
        )
