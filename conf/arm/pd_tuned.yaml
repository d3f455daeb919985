# @package _global_
# Study arm: pd at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune2/pd/tuned.json).
defaults:
  - override /controller: pd
study:
  arm: pd_tuned
controller:
  K_p: 66320619.65511158
  K_d: 66644.92061800766
