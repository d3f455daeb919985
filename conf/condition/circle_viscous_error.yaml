# @package _global_
# Robustness study condition (held_out): controller's viscous friction 3x the plant's.
defaults:
  - override /trajectory: circle
  - override /mismatch: parameters
study:
  condition: circle_viscous_error
  split: held_out
  description: "controller's viscous friction 3x the plant's"
mismatch:
  viscous_friction: 3.0
