# @package _global_
# Study arm: Koren's contouring correction on the plain adaptive law at its defaults.
defaults:
  - override /controller: contouring
study:
  arm: contouring_default
