# Sun's leg cross-coupling in the adaptive law (SPEC 15; Sun 2003, Ren, Mills and Sun 2006-2007):
# eps_L = L e (L the legs' Laplacian, (L e)_i = 2 e_i - e_{i+1} - e_{i-1}), coupled error
# e*_L = e + beta integral(eps_L), u = q_d_dot - beta L e - Lambda e*_L (so r = e*_L_dot + Lambda
# e*_L exactly, no acceleration needed), F = Y theta_hat - K_r r - K_e e*_L. K_r, K_e, Lambda: the
# paper's (18 N s/m, 50.4 N/m, 0.04 1/s). beta 0.324 1/s = 1 / (3 Gamma): the coupled error's
# corner on the legs' differential modes (3 beta) at A-S's 1 / Gamma. beta = 0 is
# controller=adaptive bit for bit. Its partner: controller=cross_coupled_diagonal.
defaults:
  - /schema/controller/cross_coupled@_here_
  - _self_
