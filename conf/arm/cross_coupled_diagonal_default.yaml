# @package _global_
# Study arm: the diagonal partner of cross_coupled at the same defaults (L replaced by diag(L) = 2 I).
defaults:
  - override /controller: cross_coupled_diagonal
study:
  arm: cross_coupled_diagonal_default
