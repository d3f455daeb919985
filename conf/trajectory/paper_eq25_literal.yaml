# Paper eq. 25 exactly as printed: phi_f is added to phi_I, so phi ends at 70 deg.
name: paper_eq25_literal
kind: paper_eq25_literal
speed: 1.0
