# @package _global_
# Study arm: adaptive at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune2/adaptive/tuned.json).
defaults:
  - override /controller: adaptive
study:
  arm: adaptive_tuned
controller:
  K_r: 49863.39348953769
  K_e: 7059145.364418177
  Lambda: 1441.5751317789532
