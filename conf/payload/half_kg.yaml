# A 0.5 kg payload at the platform's centroid from the start, in the true plant only.
defaults:
  - /schema/payload/payload@_here_
  - _self_
name: half_kg
mass: 0.5  # kg
