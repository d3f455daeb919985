# @package _global_
# The robustness study's training conditions (SPEC 14; issue 13): what prr-tune tunes on.
#   prr-tune --controller as --experiment robustness_train ...
#   prr-run --multirun experiment=robustness_train arm=as_paper,adaptive_paper,pd_default
#     hydra/launcher=joblib   (controllers on them; the preset sweeps only the conditions, so
#     that prr-tune can use it as its training set)
# Eight conditions on the paper move at 0.2x speed; each condition preset
# (conf/condition/train_*.yaml) states its effect and magnitude. Every run has realistic
# measurement noise (1 um, 0.1 mm/s rms) and 5 replicates, each a robot of its own (SPEC 16,
# conf/population/robots.yaml: training robots from seeds 7000-7004; the held-out study's come
# from 9000 on), and the same 5 N*m torque limit (a motor with about 5x the move's 1 N*m peak).
defaults:
  - override /population: robots
experiment_name: robustness_train
population:
  seed: 7000
report:
  name: robustness-train
sim:
  replicates: 5
  torque_limit: 5.0
  sensor:
    position_noise: 1.0e-6
    velocity_noise: 1.0e-4
    seed: 0
output:
  timeseries: false
hydra:
  sweeper:
    params:
      condition: train_nominal,train_step_leg1,train_step_all,train_coulomb_unequal,train_platform_mass,train_lag,train_sensing,train_payload_1kg
