# @package _global_
# Robustness study condition (held_out): controller's slider effective mass 20 % low (0.8x).
defaults:
  - override /trajectory: circle
  - override /mismatch: parameters
study:
  condition: circle_slider_mass
  split: held_out
  description: "controller's slider effective mass 20 % low (0.8x)"
mismatch:
  slider_effective_mass: 0.8
