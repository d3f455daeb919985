# No payload. Payloads sit at the platform's centroid, in the true plant only: the controllers
# start from the nominal (payload-free) parameters, which is the paper's parametric
# uncertainty. Keys: mass (kg), inertia (kg m^2 about the centroid), step_time (s; null:
# present from the start).
defaults:
  - /schema/payload/payload@_here_
  - _self_
name: none
