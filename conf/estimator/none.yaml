# No adaptation: theta_hat stays at the nominal parameters.
name: none
adapt: false
prediction: none
