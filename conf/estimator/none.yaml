# No adaptation: theta_hat stays at the nominal parameters.
defaults:
  - /schema/estimator/estimator@_here_
  - _self_
name: none
mode: none
