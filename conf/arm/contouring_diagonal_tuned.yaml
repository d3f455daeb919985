# @package _global_
# Study arm: the diagonal partner of the tuned contouring, its gains, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/contouring/tuned.json).
defaults:
  - override /controller: contouring_diagonal
study:
  arm: contouring_diagonal_tuned
controller:
  K_r: 399179.1640047723
  K_e: 292.9951057931921
  Lambda: 1.347947424894876
  K_c: 18635.94993475139
  K_cd: 85.12243899862156
