"""prr-run's sweeper as a Hydra plugin (Hydra instantiates plugins only from the
``hydra_plugins`` namespace package): see :mod:`.sweeper`.

The modules Hydra need not see are named with a leading underscore: Hydra's plugin scan
executes every other module of ``hydra_plugins`` once more (even one imported already),
which would make new classes of them and part them from the objects made before.
"""
