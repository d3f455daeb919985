# @package _global_
# Study arm: plain adaptive with the tuned A-S's e_dot and e gains, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune3/as/tuned.json).
defaults:
  - override /controller: adaptive_matched
study:
  arm: matched_tuned
controller:
  K_r: 77508.46769364095
  K_e: 93192215.89030273
  Gamma: 8.386306186812413e-05
  Lambda: 0.010619254919463838
  K_C: 2.399611214659486
