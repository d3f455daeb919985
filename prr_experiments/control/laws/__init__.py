"""The control laws, one module each (a law is one room; ``docs/architecture.md``).

A law module defines the law's record (its gains and options: the ``law`` field of
:class:`~prr_experiments.control.records.ControllerParams`), its memory record (the ``law``
field of :class:`~prr_experiments.control.records.ControllerState`, an empty record if it has
none), its compiled ``feedback`` and its factory; :mod:`prr_experiments.control.registry` maps
the record type to the feedback, one line per law.
"""
