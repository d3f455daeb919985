# @package _global_
# Robustness study condition (train): Coulomb friction 8, 10, 12 N (0.8-1.2 % of the peak).
defaults:
  - override /trajectory: paper
  - override /friction: coulomb
study:
  condition: train_coulomb_unequal
  split: train
  description: "Coulomb friction 8, 10, 12 N (0.8-1.2 % of the peak)"
trajectory:
  speed: 0.2
