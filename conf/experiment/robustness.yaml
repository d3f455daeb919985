# @package _global_
# The robustness study's held-out grid (SPEC 14; issue 13): other trajectories (circle,
# multisine, the paper's own move), other legs, magnitudes and seeds than the training
# conditions. Each condition preset (conf/condition/*.yaml, split held_out) states its effect
# and magnitude in physical units and as a fraction of the move's peak slider force.
#   prr-run --multirun experiment=robustness hydra/launcher=joblib
# Every run has realistic measurement noise (1 um, 0.1 mm/s rms; sensor seeds 1000-1049) and
# 50 replicates, each a robot of its own (SPEC 16, conf/population/robots.yaml: seeds
# 9000-9049, apart from the training robots), the same robot for every arm (the pairing),
# under a 5 N*m torque limit (the paper's move: none). The arms: every law of the
# synchronization family and its diagonal partner (A-S's is matched: adaptive_matched), plain
# adaptive and PD, at the paper's gains or the laws' defaults and tuned (conf/arm/*_tuned.yaml,
# from prr-tune on robustness_train; a partner carries its law's tuned gains).
defaults:
  - override /population: robots
experiment_name: robustness
population:
  seed: 9000
report:
  name: robustness
sim:
  replicates: 50
  torque_limit: 5.0
  sensor:
    position_noise: 1.0e-6
    velocity_noise: 1.0e-4
    seed: 1000
output:
  timeseries: false
hydra:
  sweeper:
    params:
      condition: paper_move,circle_nominal,multisine_nominal,circle_step_leg2,circle_step_all,circle_step_leg2_large,circle_impulse_leg3,circle_impulse_all,multisine_periodic_leg1,multisine_periodic_all,multisine_noise_leg2,circle_coulomb_equal,circle_stribeck_unequal,circle_lugre_unequal,circle_platform_mass,circle_slider_mass,circle_viscous_error,circle_calibration,circle_lag,circle_delay,circle_torque_constant,circle_sensing,multisine_payload_half,circle_payload_2kg
      arm: as_paper,adaptive_paper,matched_paper,pd_default,cross_coupled_default,cross_coupled_diagonal_default,contouring_default,contouring_diagonal_default,as_tuned,adaptive_tuned,matched_tuned,pd_tuned,cross_coupled_tuned,cross_coupled_diagonal_tuned,contouring_tuned,contouring_diagonal_tuned
