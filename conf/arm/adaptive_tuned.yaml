# @package _global_
# Study arm: adaptive at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune3/adaptive/tuned.json).
defaults:
  - override /controller: adaptive
study:
  arm: adaptive_tuned
controller:
  K_r: 1373.0841068069901
  K_e: 46597731.94092049
  Lambda: 2547.12214246115
