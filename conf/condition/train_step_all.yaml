# @package _global_
# Robustness study condition (train): step 16.7 N on every leg from 40 ms (50 N in all, 5.0 %).
defaults:
  - override /trajectory: paper
  - override /disturbance: step
study:
  condition: train_step_all
  split: train
  description: "step 16.7 N on every leg from 40 ms (50 N in all, 5.0 %)"
trajectory:
  speed: 0.2
disturbance:
  legs: [1.0, 1.0, 1.0]
  magnitude: 16.6667
  start_time: 0.04
