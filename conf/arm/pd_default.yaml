# @package _global_
# Study arm: joint-space PD at the project's default gains.
defaults:
  - override /controller: pd
study:
  arm: pd_default
