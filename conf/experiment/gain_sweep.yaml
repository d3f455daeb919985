# @package _global_
# A-S over its synchronization gains Gamma and K_C, beside plain adaptive control (use with
# --multirun). The adaptive runs ignore Gamma (it is 0 by definition) and K_C has no effect on
# them; every A-S run is paired with the adaptive run at the same payload.
experiment_name: gain_sweep
report:
  name: gain-sweep
hydra:
  sweeper:
    params:
      controller: as,adaptive
      controller.Gamma: 0.25,0.5,1.03,2,4
      controller.K_C: 0.5,1,2
      payload: none,one_kg
