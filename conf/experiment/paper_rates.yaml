# @package _global_
# The paper's experiment across control rates (use with --multirun).
defaults:
  - override /controller: as
  - override /trajectory: paper
experiment_name: paper_rates
output:
  figures: false
hydra:
  sweeper:
    params:
      sim.control_rate: 2500,5000,10000,20000,40000
