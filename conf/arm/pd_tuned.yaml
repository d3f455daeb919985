# @package _global_
# Study arm: pd at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/pd/tuned.json).
defaults:
  - override /controller: pd
study:
  arm: pd_tuned
controller:
  K_p: 631441.5718586176
  K_d: 388928.40730258677
