# @package _global_
# Which synchronization helps? (SPEC 15; issue 24, item 7). Every law of the synchronization
# family and its diagonal partner at their defaults, with plain adaptive and PD as references:
#   prr-run --multirun experiment=sync_family hydra/launcher=joblib
# 8 controllers x 9 conditions = 72 runs of 20 replicates: the paper's own move (paper_move, no
# torque limit) and the robustness study's eight training conditions (conf/condition/train_*.yaml,
# the paper move at 0.2x speed), with the training study's measurement noise (1 um, 0.1 mm/s rms)
# and 5 N*m torque limit. Each replicate is a robot of its own (SPEC 16,
# conf/population/robots.yaml), drawn from seed 7000 on as the training study's robots are
# (7000-7004 are its five; 7005-7019 are new), the same robot and sensor seeds under every
# controller: replicate r of one condition is paired across controllers. contouring runs on its
# default base, plain adaptive (its default K_c, K_cd are sized for it; on PD's 4,000 times
# larger gains they would change nothing). The report (prr-report <sweep> --name sync-family;
# written at the end of the sweep) gives each law's paired ratios to its partner and to A-S.
defaults:
  - override /population: robots
experiment_name: sync_family
population:
  seed: 7000
report:
  name: sync-family
sim:
  replicates: 20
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
      condition: paper_move,train_nominal,train_step_leg1,train_step_all,train_coulomb_unequal,train_platform_mass,train_lag,train_sensing,train_payload_1kg
      controller: as,as_diagonal,cross_coupled,cross_coupled_diagonal,contouring,contouring_diagonal,adaptive,pd
