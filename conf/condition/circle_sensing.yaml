# @package _global_
# Robustness study condition (held_out): encoder 2048 counts/rev, velocity by filtered difference (2000 rad/s).
defaults:
  - override /trajectory: circle
study:
  condition: circle_sensing
  split: held_out
  description: "encoder 2048 counts/rev, velocity by filtered difference (2000 rad/s)"
sim:
  sensor:
    encoder_counts: 2048
    velocity: filtered_difference
    velocity_noise: 0.0  # the study's base velocity noise applies to exact velocities only
