# Smooth Coulomb plus viscous friction at each slider of the true plant:
# F = F_c tanh(v / v_c) + f_v v, per leg (legs differ: coulomb 8, 10, 12 N by default), v_c 1 mm/s;
# viscous null: the robot's f_v. Ball-screw stages of this size: a few to tens of newtons
# (SPEC 13, an order of magnitude, not a datasheet).
defaults:
  - /schema/friction/coulomb@_here_
  - _self_
