# @package _global_
# Robustness study condition (held_out): nominal, multisine 1 s (peak slider force 830 N).
defaults:
  - override /trajectory: multisine
study:
  condition: multisine_nominal
  split: held_out
  description: "nominal, multisine 1 s (peak slider force 830 N)"
trajectory:
  duration: 1.0
