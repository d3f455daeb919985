# SIMULATION ONLY: the prediction error uses the plant's true parameters. Labelled "oracle"
# in every output.
defaults:
  - /schema/estimator/estimator@_here_
  - _self_
name: oracle
mode: oracle
