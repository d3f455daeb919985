# @package _global_
# Study arm: A-S at the paper's gains (K_r 18, K_e 50.4, Gamma 1.03, Lambda 0.04, K_C 1).
defaults:
  - override /controller: as
study:
  arm: as_paper
