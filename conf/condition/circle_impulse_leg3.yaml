# @package _global_
# Robustness study condition (held_out): impulse 160 N for 2 ms on leg 3 at 0.2 s (50 % of the peak, 0.32 N s).
defaults:
  - override /trajectory: circle
  - override /disturbance: impulse
study:
  condition: circle_impulse_leg3
  split: held_out
  description: "impulse 160 N for 2 ms on leg 3 at 0.2 s (50 % of the peak, 0.32 N s)"
disturbance:
  legs: [0.0, 0.0, 1.0]
  magnitude: 160.0
  start_time: 0.2
  duration: 0.002
