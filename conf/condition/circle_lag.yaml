# @package _global_
# Robustness study condition (held_out): actuator lag T_a = 2 ms.
defaults:
  - override /trajectory: circle
  - override /actuator: lag
study:
  condition: circle_lag
  split: held_out
  description: "actuator lag T_a = 2 ms"
actuator:
  time_constant: 0.002
