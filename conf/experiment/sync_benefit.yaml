# @package _global_
# Does the synchronization error help, where, and by how much? (use with --multirun)
#   prr-run --multirun experiment=sync_benefit hydra/launcher=joblib
# 4 controllers x 4 payloads x 3 control rates x 3 speeds (paper, 2x and 5x slower) x
# 2 estimators = 288 runs; plain adaptive is A-S with Gamma = 0, so each A-S run has a partner
# that differs only in the synchronization term, and adaptive_matched (plain adaptive with
# A-S's e_dot and e gains) a partner that differs only in what the synchronization adds beyond
# a larger velocity gain (issue 16). PD has no estimator (its two estimator settings give the
# same run).
experiment_name: sync_benefit
report:
  name: sync-benefit
hydra:
  sweeper:
    params:
      controller: as,adaptive,adaptive_matched,pd
      payload: none,half_kg,one_kg,two_kg
      sim.control_rate: 5000,10000,20000
      trajectory.speed: 1,0.5,0.2
      estimator: composite,oracle
