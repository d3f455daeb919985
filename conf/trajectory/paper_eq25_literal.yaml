# Paper eq. 25 exactly as printed: phi_f is added to phi_I, so phi ends at 70 deg.
defaults:
  - /schema/trajectory/paper_eq25_literal@_here_
  - _self_
