# @package _global_
# Robustness study condition (held_out): one-sample (100 us) command delay.
defaults:
  - override /trajectory: circle
study:
  condition: circle_delay
  split: held_out
  description: "one-sample (100 us) command delay"
actuator:
  delay_samples: 1
