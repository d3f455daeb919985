# @package _global_
# Robustness study condition (held_out): payload 0.5 kg.
defaults:
  - override /trajectory: multisine
  - override /payload: half_kg
study:
  condition: multisine_payload_half
  split: held_out
  description: "payload 0.5 kg"
trajectory:
  duration: 1.0
