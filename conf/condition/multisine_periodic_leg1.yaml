# @package _global_
# Robustness study condition (held_out): periodic 40 N at 15 Hz on leg 1 from 0.1 s (4.8 % of the multisine's peak slider force).
defaults:
  - override /trajectory: multisine
  - override /disturbance: periodic
study:
  condition: multisine_periodic_leg1
  split: held_out
  description: "periodic 40 N at 15 Hz on leg 1 from 0.1 s (4.8 % of the multisine's peak slider force)"
trajectory:
  duration: 1.0
disturbance:
  legs: [1.0, 0.0, 0.0]
  magnitude: 40.0
  start_time: 0.1
  frequency: 15.0
