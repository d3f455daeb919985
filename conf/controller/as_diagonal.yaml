# The diagonal partner of A-S (SPEC 15): A-S's joint-space feedback with its inter-leg part
# removed. For the printed A-S law that is the gain-matched plain adaptive controller
# (controller=adaptive_matched) under the family's name: its keys are the A-S gains (defaults:
# the paper's), and it runs Gamma = 0 with K_r' = K_r (1 + Gamma) + (K_r Lambda + K_e) Gamma K_C,
# Lambda' = K_r Lambda / K_r' (A-S's own e_dot and e gains). What A-S beats it by is what
# coupling the legs does. docs/controllers.md, "Diagonal partners".
defaults:
  - /schema/controller/as_diagonal@_here_
  - _self_
