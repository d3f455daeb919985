# Makes conf/ importable as the package `prr_experiments.conf` (see pyproject), so Hydra finds
# these configs with `pkg://prr_experiments.conf` both in the repository and in a wheel.
