# @package _global_
# Robustness study condition (train): actuator lag T_a = 0.5 ms.
defaults:
  - override /trajectory: paper
  - override /actuator: lag
study:
  condition: train_lag
  split: train
  description: "actuator lag T_a = 0.5 ms"
trajectory:
  speed: 0.2
actuator:
  time_constant: 0.0005
