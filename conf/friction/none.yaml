# The robot's own viscous friction only (robot.viscous_friction, paper Table 1: 1.3e-4 kg/s):
# the paper's ideal plant.
defaults:
  - /schema/friction/none@_here_
  - _self_
