# @package _global_
# Study arm: as at its best, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune3/as/tuned.json).
defaults:
  - override /controller: as
study:
  arm: as_tuned
controller:
  K_r: 77508.46769364095
  K_e: 93192215.89030273
  Gamma: 8.386306186812413e-05
  Lambda: 0.010619254919463838
  K_C: 2.399611214659486
