# @package _global_
# Robustness study condition (held_out): nominal, circle r = 10 mm, 0.2 s per turn (peak slider force 322 N).
defaults:
  - override /trajectory: circle
study:
  condition: circle_nominal
  split: held_out
  description: "nominal, circle r = 10 mm, 0.2 s per turn (peak slider force 322 N)"
