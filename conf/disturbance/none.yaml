# No external disturbance.
defaults:
  - /schema/disturbance/none@_here_
  - _self_
