# @package _global_
# Robustness study condition (held_out): torque constants off by +5, -5, 0 %.
defaults:
  - override /trajectory: circle
study:
  condition: circle_torque_constant
  split: held_out
  description: "torque constants off by +5, -5, 0 %"
actuator:
  torque_constant_error: [0.05, -0.05, 0.0]
