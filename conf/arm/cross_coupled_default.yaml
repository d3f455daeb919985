# @package _global_
# Study arm: Sun's leg cross-coupling in the adaptive law at its defaults (the paper's K_r, K_e, Lambda; beta 0.324 1/s).
defaults:
  - override /controller: cross_coupled
study:
  arm: cross_coupled_default
