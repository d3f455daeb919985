# @package _global_
# Robustness study condition (held_out): periodic 13.3 N at 15 Hz on every leg, in phase, from 0.1 s (40 N in all).
defaults:
  - override /trajectory: multisine
  - override /disturbance: periodic
study:
  condition: multisine_periodic_all
  split: held_out
  description: "periodic 13.3 N at 15 Hz on every leg, in phase, from 0.1 s (40 N in all)"
trajectory:
  duration: 1.0
disturbance:
  legs: [1.0, 1.0, 1.0]
  magnitude: 13.333
  start_time: 0.1
  frequency: 15.0
