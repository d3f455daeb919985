# Plain adaptive control matched to an A-S controller (the gain-matched ablation, issue 16).
# Its keys are the A-S gains (defaults: the paper's); it runs plain adaptive control (Gamma = 0)
# with K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C, Lambda' = K_r Lambda / K_r' and
# K_e' = K_e, so that its e_dot and e feedback equal A-S's: what is left between the two is
# A-S's coupling term, its u inside Y theta_hat and the adaptation. The derived gains are in
# metrics.json (applied_K_r, applied_Lambda, ...). K_C only scales the logged eps.
# Pair it with A-S in a sweep: controller=as,adaptive,adaptive_matched controller.K_e=...
defaults:
  - /schema/controller/adaptive_matched@_here_
  - _self_
