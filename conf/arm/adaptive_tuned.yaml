# @package _global_
# Study arm: adaptive at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/adaptive/tuned.json).
defaults:
  - override /controller: adaptive
study:
  arm: adaptive_tuned
controller:
  K_r: 391351.76997062896
  K_e: 536198.6595204159
  Lambda: 0.026691117655070266
