# @package _global_
# Robustness study condition (held_out): Coulomb friction 10 N on every leg (3.1 % of the peak).
defaults:
  - override /trajectory: circle
  - override /friction: coulomb
study:
  condition: circle_coulomb_equal
  split: held_out
  description: "Coulomb friction 10 N on every leg (3.1 % of the peak)"
friction:
  coulomb: [10.0, 10.0, 10.0]
