"""The control laws' registry: a law's record type and its compiled feedback.

:func:`law_feedback` is what the compiled step calls; numba replaces it, when it compiles a
step for a controller, by the feedback of the law whose record that controller's
``params.law`` is (dispatch on the record's type, at compile time: a run compiles only the law
it runs, and adding a law changes neither the step nor the loop). Every feedback has the
signature ``feedback(params, state, reference, motion, signals) -> force`` (slider forces
before saturation, N, (3,)) and writes the sample's ``eps``, ``e*`` and ``r`` into ``signals``.

A law module registers its feedback with :func:`register_law`; the package
:mod:`prr_experiments.control.laws` imports every law module (one line a law), so a controller's
law is registered before any step is compiled for it.
"""

from __future__ import annotations

from numba.core.errors import TypingError
from numba.extending import overload

#: Law record type -> its compiled feedback.
LAWS: dict[type, object] = {}


def register_law(record_type: type):
    """Decorator: ``feedback`` (a compiled function) is the law of ``record_type``."""

    def register(feedback):
        LAWS[record_type] = feedback
        return feedback

    return register


def law_feedback(params, state, reference, motion, signals):
    """The slider forces of the law of ``params.law`` (compiled code only)."""
    raise NotImplementedError("law_feedback is resolved by numba inside compiled code")


@overload(law_feedback)
def _law_feedback(params, state, reference, motion, signals):
    law_record = params.types[params.fields.index("law")]
    law_type = getattr(law_record, "instance_class", None)
    feedback = LAWS.get(law_type)
    if feedback is None:
        raise TypingError(f"no control law is registered for the record {law_type!r}")

    def dispatch(params, state, reference, motion, signals):
        return feedback(params, state, reference, motion, signals)

    return dispatch
