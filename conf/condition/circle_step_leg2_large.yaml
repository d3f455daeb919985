# @package _global_
# Robustness study condition (held_out): step 64 N on leg 2 from 0.1 s (20 %).
defaults:
  - override /trajectory: circle
  - override /disturbance: step
study:
  condition: circle_step_leg2_large
  split: held_out
  description: "step 64 N on leg 2 from 0.1 s (20 %)"
disturbance:
  legs: [0.0, 1.0, 0.0]
  magnitude: 64.0
  start_time: 0.1
