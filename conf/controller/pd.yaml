# Joint-space PD with nominal-model feedforward of the reference (our baseline, not the
# paper's): 95 rad/s, damping 0.48 on the 22.1 kg reflected slider mass.
name: pd
K_p: 2.0e5     # N/m
K_d: 2.0e3     # N s/m
feedforward: true
