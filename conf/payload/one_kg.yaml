# A 1.0 kg payload at the platform's centroid from the start, in the true plant only.
defaults:
  - /schema/payload/payload@_here_
  - _self_
name: one_kg
mass: 1.0  # kg
