# @package _global_
# Robustness study condition (held_out): step 5.33 N on every leg from 0.1 s (16 N in all, 5.0 %).
defaults:
  - override /trajectory: circle
  - override /disturbance: step
study:
  condition: circle_step_all
  split: held_out
  description: "step 5.33 N on every leg from 0.1 s (16 N in all, 5.0 %)"
disturbance:
  legs: [1.0, 1.0, 1.0]
  magnitude: 5.3333
  start_time: 0.1
