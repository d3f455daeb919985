# @package _global_
# Robustness study condition (held_out): payload 2 kg.
defaults:
  - override /trajectory: circle
  - override /payload: two_kg
study:
  condition: circle_payload_2kg
  split: held_out
  description: "payload 2 kg"
