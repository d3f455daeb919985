# @package _global_
# Study arm: plain adaptive at the paper's K_r, K_e, Lambda (A-S with the synchronization term off).
defaults:
  - override /controller: adaptive
study:
  arm: adaptive_paper
