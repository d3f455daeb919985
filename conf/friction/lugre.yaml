# LuGre friction (Canudas de Wit et al. 1995), one bristle state z per leg:
# z_dot = v - sigma_0 |v| z / g(v), g(v) = F_c + (F_s - F_c) exp(-(v/v_s)^2),
# F = sigma_0 z + sigma_1 z_dot + sigma_2 v. Canonical sigma_0 1e5 N/m, sigma_1 316 N s/m,
# sigma_2 0.4 N s/m; F_c and F_s scaled to the stage (8, 10, 12 N and 1.3 times that), v_s 5 mm/s.
defaults:
  - /schema/friction/lugre@_here_
  - _self_
