# SIMULATION ONLY: the prediction error uses the plant's true parameters. Labelled "oracle"
# in every output.
name: oracle
adapt: true
prediction: oracle
estimated: [platform_mass, platform_inertia, slider_effective_mass]
filter_rate: 100.0
forgetting: 0.5
adaptation_rate: 20.0
gain_bound_ratio: 10.0
initial_gain: null
