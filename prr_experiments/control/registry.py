"""The control laws' registry: a law's record type and its compiled feedback.

When numba compiles the step (:func:`prr_experiments.control.step.controller_step`) for a
controller, :func:`feedback_of` picks the feedback of the law whose record that controller's
``params.law`` is (dispatch on the record's type, at compile time: a run compiles only the law
it runs, the law is inlined into the step, and adding a law changes neither the step nor the
loop). Every feedback has the
signature ``feedback(params, state, reference, motion, signals) -> force`` (slider forces
before saturation, N, (3,)) and writes the sample's ``eps``, ``e*`` and ``r`` into ``signals``.

A law module registers its feedback with :func:`register_law`; the package
:mod:`prr_experiments.control.laws` imports every law module (one line a law), so a controller's
law is registered before any step is compiled for it.
"""

from __future__ import annotations

from numba.core.errors import TypingError

#: Law record type -> its compiled feedback.
LAWS: dict[type, object] = {}


def register_law(record_type: type):
    """Decorator: ``feedback`` (a compiled function) is the law of ``record_type``."""

    def register(feedback):
        LAWS[record_type] = feedback
        return feedback

    return register


def feedback_of(params_type):
    """The compiled feedback of the law whose record is the ``law`` field of the numba type
    ``params_type`` (a ``ControllerParams``), for typing the step.

    Raises
    ------
    numba.core.errors.TypingError
        If no law is registered for that record.
    """
    law_record = params_type.types[params_type.fields.index("law")]
    law_type = getattr(law_record, "instance_class", None)
    feedback = LAWS.get(law_type)
    if feedback is None:
        raise TypingError(f"no control law is registered for the record {law_type!r}")
    return feedback
