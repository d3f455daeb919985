"""The sampler of a ``prr-tune`` study, seeded so that a resumed study draws new points.

A TPE sampler seeded with the same number in every session repeats, after a resume, the
random start-up points of the first session (they come from the same random stream): the
"added" trials would be copies of earlier ones. The seed of a session is therefore derived
from the study's seed and the number of trials it already has, a different but reproducible
stream per session (the same for every controller given the same seed and budget split).
"""

from __future__ import annotations

import numpy as np
import optuna


def session_seed(seed: int, existing_trials: int) -> int:
    """The sampler seed of a session that starts with ``existing_trials`` trials.

    Parameters
    ----------
    seed : int
        The study's seed (``--seed``).
    existing_trials : int
        Trials already in the study (0 for a new one).

    Returns
    -------
    int
        ``seed`` itself for a new study; for a resumed one, a seed from an independent stream
        (``numpy.random.SeedSequence([seed, existing_trials])``), in [0, 2**32).
    """
    if existing_trials == 0:
        return seed
    return int(np.random.SeedSequence([seed, existing_trials]).generate_state(1)[0])


def reseed(study: optuna.Study, seed: int) -> optuna.Study:
    """Give ``study`` (new or loaded) the TPE sampler of this session: seeded with
    :func:`session_seed` of ``seed`` and the trials it has. Returns ``study``."""
    study.sampler = optuna.samplers.TPESampler(seed=session_seed(seed, len(study.trials)))
    return study
