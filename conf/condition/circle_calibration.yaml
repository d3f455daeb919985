# @package _global_
# Robustness study condition (held_out): guide angles off by +0.5, -0.5, 0 deg in the controller's model.
defaults:
  - override /trajectory: circle
  - override /mismatch: calibration
study:
  condition: circle_calibration
  split: held_out
  description: "guide angles off by +0.5, -0.5, 0 deg in the controller's model"
mismatch:
  guide_angle_offsets: [0.008726646, -0.008726646, 0.0]
