# A 2.0 kg payload at the platform's centroid from the start, in the true plant only.
defaults:
  - /schema/payload/payload@_here_
  - _self_
name: two_kg
mass: 2.0  # kg
