# @package _global_
# Study arm: the diagonal partner of the tuned as, its gains, tuned by prr-tune on experiment=robustness_train
# (written by scripts/tuned_arms.py from outputs/tune5/as/tuned.json).
defaults:
  - override /controller: adaptive_matched
study:
  arm: matched_tuned
controller:
  K_r: 387992.51456632925
  K_e: 1565.8216842224404
  Gamma: 0.0040083330011687545
  Lambda: 1.5853619647085104
  K_C: 0.11783353951955498
