# Adaptive synchronization (paper eqs. 8-15). Gains from the paper's section IV (identity
# matrices, SI units assumed): K_r 18 N s/m, K_e 50.4 N/m, Gamma 1.03 s, Lambda 0.04 1/s; K_C is
# not given: identity. Gamma = 0 makes it plain adaptive control. variant: printed (eqs.
# 10-12 as printed) | lyapunov (its Lyapunov argument holds exactly). accel_estimate, the
# q_ddot in u_dot that no sensor gives: desired (q_d_ddot; default) | filtered_difference
# (stable only if Gamma (1 + Lambda K_C) < coth(accel_filter_rate / (2 control_rate))).
# docs/controllers.md has the equations as implemented and every deviation.
defaults:
  - /schema/controller/as@_here_
  - _self_
