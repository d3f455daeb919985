# @package _global_
# Robustness study condition (held_out): Stribeck friction F_c 6, 12, 9 N, F_s 1.3 F_c.
defaults:
  - override /trajectory: circle
  - override /friction: stribeck
study:
  condition: circle_stribeck_unequal
  split: held_out
  description: "Stribeck friction F_c 6, 12, 9 N, F_s 1.3 F_c"
friction:
  coulomb: [6.0, 12.0, 9.0]
  static: [7.8, 15.6, 11.7]
