# Rest-to-rest move between any two poses (x, y in m, phi in rad): start (default the paper's
# (0, 0, 10 deg)), end (default (20 mm, 10 mm, 60 deg)), move_time (s, default 20 ms), profile
# sinusoidal (eq. 25's shape) | quintic (here).
defaults:
  - /schema/trajectory/point_to_point@_here_
  - _self_
profile: quintic
