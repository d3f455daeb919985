# @package _global_
# Which synchronization helps? (SPEC 15; issue 24, item 7). Every law of the synchronization
# family and its diagonal partner at their defaults, with plain adaptive and PD as references:
#   prr-run --multirun experiment=sync_family hydra/launcher=joblib
# 8 controllers x 9 conditions = 72 runs of 5 replicates: the paper's own move (paper_move, no
# torque limit) and the robustness study's eight training conditions (conf/condition/train_*.yaml,
# the paper move at 0.2x speed), with the training study's measurement noise (1 um, 0.1 mm/s rms;
# sensor seeds 0-4, the same in every controller's runs: replicate r of one condition is paired
# across controllers) and 5 N*m torque limit. contouring runs on its default base, plain adaptive
# (its default K_c, K_cd are sized for it; on PD's 4,000 times larger gains they would change
# nothing). The report (prr-report <sweep> --name sync-family; written at the end of the sweep)
# gives each law's paired ratios to its partner and to A-S.
experiment_name: sync_family
report:
  name: sync-family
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
      condition: paper_move,train_nominal,train_step_leg1,train_step_all,train_coulomb_unequal,train_platform_mass,train_lag,train_sensing,train_payload_1kg
      controller: as,as_diagonal,cross_coupled,cross_coupled_diagonal,contouring,contouring_diagonal,adaptive,pd
