# Joint-space PD with nominal-model feedforward of the reference (our baseline, not the
# paper's): K_p 2e5 N/m, K_d 2e3 N s/m give 95 rad/s, damping 0.48 on the 22.1 kg reflected
# slider mass. PD has no estimator (the estimator group does not apply to it).
defaults:
  - /schema/controller/pd@_here_
  - _self_
