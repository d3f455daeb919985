# @package _global_
# Robustness study condition (train): nominal, paper move at 0.2x speed (100 ms; peak slider force 1009 N).
defaults:
  - override /trajectory: paper
study:
  condition: train_nominal
  split: train
  description: "nominal, paper move at 0.2x speed (100 ms; peak slider force 1009 N)"
trajectory:
  speed: 0.2
