# @package _global_
# Study arm: plain adaptive with the tuned A-S's e_dot and e gains, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune2/as/tuned.json).
defaults:
  - override /controller: adaptive_matched
study:
  arm: matched_tuned
controller:
  K_r: 6485.748778893897
  K_e: 63292368.34335878
  Gamma: 0.0014305530488552911
  Lambda: 0.09059623946621519
  K_C: 0.7189150599047491
