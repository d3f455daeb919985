# @package _global_
# Study arm: the diagonal partner of the tuned cross_coupled, its gains, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/cross_coupled/tuned.json).
defaults:
  - override /controller: cross_coupled_diagonal
study:
  arm: cross_coupled_diagonal_tuned
controller:
  K_r: 16.353939703479334
  K_e: 1227.1109024815541
  Lambda: 9962.48817829792
  beta: 0.2517302407132423
