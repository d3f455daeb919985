# Gradient adaptation only: theta_hat_dot = -P(0) Y^T r (no prediction term, P fixed).
defaults:
  - /schema/estimator/estimator@_here_
  - _self_
name: gradient
mode: gradient
