# Koren's contouring control moved to the platform's path (SPEC 15; Koren 1980): contour error
# eps_c = n^T dp (n the desired path's normal; at path speeds <= v_min the whole position error
# dp), task-space correction w = -(K_c eps_c + K_cd eps_c_dot) n (no moment), by J_P^-T at the
# controller's pose estimate to the sliders, added to the base law: base = adaptive (plain
# adaptive, keys K_r, K_e, Lambda) | pd (keys K_p, K_d, feedforward). dp is the controller's
# first-order pose error [J_P^-1 e]_xy (a documented deviation). K_c 92.6 N/m, K_cd 161.5 N s/m:
# A-S's joint-space gains (51.12 N/m, 89.19 N s/m) mapped to the path normal at the paper move's
# start; sized for base = adaptive (PD's own gains are 4,000 times larger). v_min 1 mm/s.
# K_c = K_cd = 0 is the base law bit for bit. Its partner: controller=contouring_diagonal.
defaults:
  - /schema/controller/contouring@_here_
  - _self_
