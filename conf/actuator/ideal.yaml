# Ideal motors: the slider force is 2 pi / l times the commanded torque at once. Keys that apply
# to every actuator: delay_samples (whole control periods), torque_constant_error (per motor,
# the motor gives (1 + g_i) tau_cmd), torque_noise (N*m standard deviation), seed.
defaults:
  - /schema/actuator/ideal@_here_
  - _self_
