# Paper eq. 25, 50-degree reading (SPEC 4): from (0, 0, 10 deg) to (20 mm, 10 mm, 60 deg) in
# 20 ms, rest to rest, then held. Eq. 25 as printed ends at 70 deg: see paper_eq25_literal.
# speed: time scaling (0.5 = twice as slow).
defaults:
  - /schema/trajectory/paper@_here_
  - _self_
