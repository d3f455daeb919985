# A step force from start_time (s) on: magnitude 20 N on leg 1 only (legs [1, 0, 0]) from 10 ms,
# for duration (null: to the end). target: sliders (N along each guide) | platform (a wrench
# (F_x, F_y, M_z); legs then scales its axes).
# Disturbances are sampled at the control instants and held over each period.
defaults:
  - /schema/disturbance/step@_here_
  - _self_
