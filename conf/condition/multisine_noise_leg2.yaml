# @package _global_
# Robustness study condition (held_out): white-noise force, 40 N rms below 200 Hz, on leg 2 (4.8 %).
defaults:
  - override /trajectory: multisine
  - override /disturbance: white_noise
study:
  condition: multisine_noise_leg2
  split: held_out
  description: "white-noise force, 40 N rms below 200 Hz, on leg 2 (4.8 %)"
trajectory:
  duration: 1.0
disturbance:
  legs: [0.0, 1.0, 0.0]
  magnitude: 40.0
  start_time: 0.0
  bandwidth: 200.0
  seed: 1000
