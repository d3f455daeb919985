# @package _global_
# Study arm: cross_coupled at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/cross_coupled/tuned.json).
defaults:
  - override /controller: cross_coupled
study:
  arm: cross_coupled_tuned
controller:
  K_r: 16.353939703479334
  K_e: 1227.1109024815541
  Lambda: 9962.48817829792
  beta: 0.2517302407132423
