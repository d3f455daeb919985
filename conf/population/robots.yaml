# A population of robots (SPEC 16): replicate r is the robot drawn with seed seed + r, the same
# for every controller, on top of the run's own effects; the controller's model stays nominal.
#   masses m_P, I_P, m, I, m_s          times U(1 -+ mass_spread)
#   per-leg Coulomb friction            U(0, coulomb_max) N added (smooth sign, v_c)
#   per-leg viscous friction            times U(1 -+ viscous_spread)
#   guide-angle offsets                 U(-+guide_angle_spread) deg
#   link-length errors                  U(-+link_length_spread) m
#   torque constants                    times U(1 -+ torque_constant_spread)
#   the disturbance's start, magnitude  + U(-+disturbance_start_spread) s (not below 0),
#                                       times U(1 -+ disturbance_magnitude_spread)
# Each replicate's row of replicates.parquet records its draw (robot_* columns); rerun one robot
# alone with sim.first_replicate=<r> sim.replicates=1.
defaults:
  - /schema/population/robots@_here_
  - _self_
