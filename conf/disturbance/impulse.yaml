# A rectangular pulse: magnitude 20 N on leg 1 only from 10 ms for 1 ms.
# Disturbances are sampled at the control instants and held over each period.
defaults:
  - /schema/disturbance/impulse@_here_
  - _self_
