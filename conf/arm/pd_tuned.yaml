# @package _global_
# Study arm: pd at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune3/pd/tuned.json).
defaults:
  - override /controller: pd
study:
  arm: pd_tuned
controller:
  K_p: 83250474.2401534
  K_d: 88378.8946836943
