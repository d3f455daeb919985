# @package _global_
# Study arm: the diagonal partner of contouring at the same defaults (only the correction's per-leg gains).
defaults:
  - override /controller: contouring_diagonal
study:
  arm: contouring_diagonal_default
