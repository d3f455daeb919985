# Bounded-gain-forgetting composite estimator (SPEC 5.3). The paper gives none of these.
name: composite
adapt: true
prediction: composite   # composite | oracle (true parameters: simulation only) | none
estimated: [platform_mass, platform_inertia, slider_effective_mass]
filter_rate: 100.0      # lambda_f (1/s)
forgetting: 0.5         # lambda_0 (1/s)
adaptation_rate: 20.0   # P_kk(0) = rate / rms_k^2 of regressor column k (1/s)
gain_bound_ratio: 10.0  # k_0 = ratio * ||P(0)||
initial_gain: null      # or six values: explicit diagonal of P(0)
