"""prr-run's SLURM launcher as a Hydra plugin (Hydra instantiates launchers only from the
``hydra_plugins`` namespace package); see :mod:`.prr_slurm_launcher`."""
