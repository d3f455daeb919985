# A first-order torque response tau_dot = (tau_cmd - tau) / T_a with time_constant T_a 0.5 ms,
# exact within each control period (the command is held).
defaults:
  - /schema/actuator/lag@_here_
  - _self_
