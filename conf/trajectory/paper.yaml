# Paper eq. 25, 50-degree reading (SPEC 4): from (0, 0, 10 deg) to (20 mm, 10 mm, 60 deg) in
# 20 ms, rest to rest, then held. Eq. 25 as printed ends at 70 deg: see paper_eq25_literal.
name: paper
kind: paper
speed: 1.0   # 0.5 = twice as slow
