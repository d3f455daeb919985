# The controller's model is the plant's (its nominal parameters are Table 1's; the payload is
# the only parametric uncertainty).
defaults:
  - /schema/mismatch/none@_here_
  - _self_
