# A 1 kg payload added at t = 10 ms (mid-move), in the true plant only.
defaults:
  - /schema/payload/payload@_here_
  - _self_
name: step_one_kg
mass: 1.0        # kg
step_time: 0.01  # s
