# Gradient adaptation only: theta_hat_dot = -P(0) Y^T r (no prediction term, P fixed).
name: gradient
adapt: true
prediction: none
estimated: [platform_mass, platform_inertia, slider_effective_mass]
filter_rate: 100.0
forgetting: 0.5
adaptation_rate: 20.0
gain_bound_ratio: 10.0
initial_gain: null
