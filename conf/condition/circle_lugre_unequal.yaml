# @package _global_
# Robustness study condition (held_out): LuGre friction F_c 12, 6, 9 N, F_s 1.3 F_c.
defaults:
  - override /trajectory: circle
  - override /friction: lugre
study:
  condition: circle_lugre_unequal
  split: held_out
  description: "LuGre friction F_c 12, 6, 9 N, F_s 1.3 F_c"
friction:
  coulomb: [12.0, 6.0, 9.0]
  static: [15.6, 7.8, 11.7]
