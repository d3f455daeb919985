# @package _global_
# Robustness study condition (train): payload 1 kg.
defaults:
  - override /trajectory: paper
  - override /payload: one_kg
study:
  condition: train_payload_1kg
  split: train
  description: "payload 1 kg"
trajectory:
  speed: 0.2
