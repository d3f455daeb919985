# Adaptive synchronization (paper eqs. 8-15). Gains from the paper's section IV (identity
# matrices, SI units assumed); K_C is not given: identity. docs/controllers.md has the
# equations as implemented and every deviation.
name: as
K_r: 18.0
K_e: 50.4
Gamma: 1.03
Lambda: 0.04
K_C: 1.0
variant: printed   # printed: eqs. 10-12 as printed | lyapunov: Lyapunov argument holds exactly
# q_ddot in u_dot, which no sensor gives: desired (q_d_ddot; default) | filtered_difference
# (stable only if Gamma (1 + Lambda K_C) < coth(accel_filter_rate / (2 control_rate))).
accel_estimate: desired
accel_filter_rate: 10000.0   # rad/s
