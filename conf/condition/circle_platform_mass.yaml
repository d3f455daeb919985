# @package _global_
# Robustness study condition (held_out): controller's platform mass 50 % high (1.5x).
defaults:
  - override /trajectory: circle
  - override /mismatch: parameters
study:
  condition: circle_platform_mass
  split: held_out
  description: "controller's platform mass 50 % high (1.5x)"
mismatch:
  platform_mass: 1.5
