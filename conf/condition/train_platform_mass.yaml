# @package _global_
# Robustness study condition (train): controller's platform mass 30 % low (0.7x the plant's).
defaults:
  - override /trajectory: paper
  - override /mismatch: parameters
study:
  condition: train_platform_mass
  split: train
  description: "controller's platform mass 30 % low (0.7x the plant's)"
trajectory:
  speed: 0.2
mismatch:
  platform_mass: 0.7
