# @package _global_
# Robustness study condition (train): encoder 4096 counts/rev, velocity by filtered difference (2000 rad/s).
defaults:
  - override /trajectory: paper
study:
  condition: train_sensing
  split: train
  description: "encoder 4096 counts/rev, velocity by filtered difference (2000 rad/s)"
trajectory:
  speed: 0.2
sim:
  sensor:
    encoder_counts: 4096
    velocity: filtered_difference
    velocity_noise: 0.0  # the study's base velocity noise applies to exact velocities only
