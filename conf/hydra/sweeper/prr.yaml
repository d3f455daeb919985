# prr-run's sweeper (hydra_plugins/prr_sweeper/sweeper.py), the default: Hydra's basic sweeper
# (its keys: params, max_batch_size; every sweep syntax) that checks the whole sweep first
# (every option composed once) and composes each distinct combination of config-group choices
# once. See README, "Sweeps".
defaults:
  - basic

_target_: hydra_plugins.prr_sweeper.sweeper.PrrSweeper
