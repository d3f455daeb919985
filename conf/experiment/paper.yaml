# @package _global_
# The paper's experiment (the default): A-S, paper move, no payload, 10 kHz.
defaults:
  - override /controller: as
  - override /trajectory: paper
  - override /payload: none
experiment_name: paper
