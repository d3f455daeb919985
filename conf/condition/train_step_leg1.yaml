# @package _global_
# Robustness study condition (train): step 50 N on leg 1 from 40 ms (5.0 % of the peak slider force).
defaults:
  - override /trajectory: paper
  - override /disturbance: step
study:
  condition: train_step_leg1
  split: train
  description: "step 50 N on leg 1 from 40 ms (5.0 % of the peak slider force)"
trajectory:
  speed: 0.2
disturbance:
  legs: [1.0, 0.0, 0.0]
  magnitude: 50.0
  start_time: 0.04
