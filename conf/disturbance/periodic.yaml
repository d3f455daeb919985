# magnitude sin(2 pi frequency (t - start_time) + phase) from start_time on: 20 N at 10 Hz on
# leg 1 only.
# Disturbances are sampled at the control instants and held over each period.
defaults:
  - /schema/disturbance/periodic@_here_
  - _self_
