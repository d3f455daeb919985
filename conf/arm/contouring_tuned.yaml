# @package _global_
# Study arm: contouring at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/contouring/tuned.json).
defaults:
  - override /controller: contouring
study:
  arm: contouring_tuned
controller:
  K_r: 399179.1640047723
  K_e: 292.9951057931921
  Lambda: 1.347947424894876
  K_c: 18635.94993475139
  K_cd: 85.12243899862156
