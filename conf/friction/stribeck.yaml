# Simscape's translational friction at each slider: F = sqrt(2e) (F_s - F_c) exp(-(v/v_st)^2)
# v/v_st + F_c tanh(v/v_c) + f_v v, v_st = v_brk sqrt(2), v_c = v_brk / 10. Defaults: F_c 8, 10,
# 12 N, F_s = 1.3 F_c, v_brk 5 mm/s (SPEC 13: F_s / F_c 1.2-1.5, 1-10 mm/s).
defaults:
  - /schema/friction/stribeck@_here_
  - _self_
