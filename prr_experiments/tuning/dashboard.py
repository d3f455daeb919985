"""What a study shows in optuna-dashboard: the attributes that say what was tuned.

``optuna-dashboard sqlite:///outputs/tune.db`` lists a study's user attributes beside its
trials. :func:`open_study` (:mod:`.study`) stores the spec's own (controller, conditions,
reference, objective, torque limit, sampler seed); this module adds, once the conditions are
composed and their sampled-data bounds known, the search ranges, the order the gains are
drawn in, and the stability cap: its margin, what it means, the ratio of the documented
default gains (the study's first trial) and each gain's range as the cap leaves it at its
widest.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from prr_experiments.control.sampled_limit import TUNING_MARGIN
from prr_experiments.tuning.sampled_cap import ConditionBound, capped_ranges, trial_ratio
from prr_experiments.tuning.search_spaces import SAMPLING_ORDER, SEARCH_SPACES

#: The user attributes :func:`dashboard_attributes` returns (so a resumed study made before
#: them gets them too).
DASHBOARD_ATTRIBUTES = ("search_ranges", "sampling_order", "stability_cap")
CAP_DESCRIPTION = (
    "each gain drawn log-uniform in its search range, its upper bound capped (in the sampling "
    "order, given the gains drawn before it and the lower bounds of those after it) so that "
    "the loop's sampled-data limit ratio (1 at the limit, at each condition's worst pose) is "
    "at most the margin on every condition (docs/controllers.md, 'In prr-tune')"
)


def dashboard_attributes(
    controller: str, bounds: Sequence[ConditionBound], default_gains: Mapping[str, float]
) -> dict:
    """The study attributes of :data:`DASHBOARD_ATTRIBUTES`, as JSON-ready values.

    Parameters
    ----------
    controller : str
        The tuned controller (a key of :data:`~.search_spaces.SEARCH_SPACES`).
    bounds : sequence of ConditionBound
        Every tuned condition's sampled-data bound (:func:`~.composition.compose_conditions`).
    default_gains : mapping of str to float
        The controller's documented gains (SI units), the study's first trial.

    Returns
    -------
    dict
        ``search_ranges`` (gain -> ``[low, high]``, SI units), ``sampling_order`` (gain
        names) and ``stability_cap`` (``margin``, ``description``, ``default_gains_ratio``,
        ``capped_ranges``: gain -> ``[low, widest capped high]``).
    """
    ranges = {gain: list(low_high) for gain, low_high in SEARCH_SPACES[controller].items()}
    cap = {
        "margin": TUNING_MARGIN,
        "description": CAP_DESCRIPTION,
        "default_gains_ratio": trial_ratio(controller, default_gains, bounds),
        "capped_ranges": {
            gain: list(low_high) for gain, low_high in capped_ranges(controller, bounds).items()
        },
    }
    return {
        "search_ranges": ranges,
        "sampling_order": list(SAMPLING_ORDER[controller]),
        "stability_cap": cap,
    }
