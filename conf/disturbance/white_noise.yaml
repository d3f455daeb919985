# Band-limited white noise from start_time on: unit-variance Gaussian samples through a
# first-order low-pass at bandwidth (Hz), times magnitude (the standard deviation, 20 N), each
# leg independent; leg 1 only by default; seeded.
# Disturbances are sampled at the control instants and held over each period.
defaults:
  - /schema/disturbance/white_noise@_here_
  - _self_
