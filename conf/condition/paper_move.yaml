# @package _global_
# Robustness study condition (held_out): nominal, the paper's own move (20 ms, peak slider force 25.2 kN), no torque limit.
defaults:
  - override /trajectory: paper
study:
  condition: paper_move
  split: held_out
  description: "nominal, the paper's own move (20 ms, peak slider force 25.2 kN), no torque limit"
sim:
  torque_limit: null
