"""The control laws, one module each (a law is one room; ``docs/architecture.md``).

A law module defines the law's record (its gains and options: the ``law`` field of
:class:`~prr_experiments.control.records.ControllerParams`) with a ``new_memory()`` method,
its memory record (the ``law`` field of
:class:`~prr_experiments.control.records.ControllerState`, an empty record if it has none), its
compiled ``feedback`` registered with :func:`~prr_experiments.control.registry.register_law`,
and its factory. Importing this package registers every law: one line each below.
"""

from prr_experiments.control.laws import (  # noqa: F401
    as_lyapunov,  # the A-S variant whose Lyapunov argument holds
    as_printed,  # A-S as printed; plain adaptive and gain-matched adaptive (Gamma = 0)
    contouring,  # Koren's contouring correction on plain adaptive or PD
    cross_coupled,  # Sun's leg cross-coupling in the adaptive law
    pd,  # joint-space PD
)
