# Platform centre on a circle, phi fixed; quintic ramps in and out (rest to rest): centre (m),
# radius 10 mm, period 0.2 s per revolution at speed 1, orientation 10 deg, 2 revolutions,
# ramp_time 0.05 s.
defaults:
  - /schema/trajectory/circle@_here_
  - _self_
