# @package _global_
# Robustness study condition (held_out): impulse 53.3 N for 2 ms on every leg at 0.2 s (160 N in all).
defaults:
  - override /trajectory: circle
  - override /disturbance: impulse
study:
  condition: circle_impulse_all
  split: held_out
  description: "impulse 53.3 N for 2 ms on every leg at 0.2 s (160 N in all)"
disturbance:
  legs: [1.0, 1.0, 1.0]
  magnitude: 53.333
  start_time: 0.2
  duration: 0.002
