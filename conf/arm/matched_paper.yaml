# @package _global_
# Study arm: plain adaptive with A-S's e_dot and e gains at the paper's A-S gains (issue 16).
defaults:
  - override /controller: adaptive_matched
study:
  arm: matched_paper
