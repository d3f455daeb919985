# @package _global_
# Robustness study condition (held_out): step 16 N on leg 2 from 0.1 s (5.0 % of the circle's peak slider force).
defaults:
  - override /trajectory: circle
  - override /disturbance: step
study:
  condition: circle_step_leg2
  split: held_out
  description: "step 16 N on leg 2 from 0.1 s (5.0 % of the circle's peak slider force)"
disturbance:
  legs: [0.0, 1.0, 0.0]
  magnitude: 16.0
  start_time: 0.1
output:
  timeseries: true  # the report's time series of each leg under A-S and its partners
