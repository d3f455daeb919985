# Bounded-gain-forgetting composite estimator (SPEC 5.3). The paper gives none of these:
# filter_rate lambda_f 100 1/s, forgetting lambda_0 0.5 1/s, adaptation_rate 20 1/s
# (P_kk(0) = rate / rms_k^2 of regressor column k along the reference), gain_bound_ratio 10
# (k_0 = ratio * ||P(0)||), initial_gain null (or six values: explicit diagonal of P(0)).
# estimated: any of platform_mass, platform_inertia, link_mass, link_inertia,
# slider_effective_mass, viscous_friction, and the per-leg friction coulomb_1..3 (with
# tanh(v / coulomb_velocity), 1 mm/s) and viscous_1..3 (SPEC 13; then theta has 12 entries).
defaults:
  - /schema/estimator/estimator@_here_
  - _self_
name: composite
mode: composite
