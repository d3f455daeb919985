# @package _global_
# A-S over its synchronization gains Gamma and K_C (use with --multirun). Gamma = 0 is plain
# adaptive control (the A-S law with e* = e, identical arithmetic), so every A-S run has its
# plain-adaptive partner at the same payload and K_C inside one grid (K_C at Gamma = 0 only
# scales the logged synchronization error), and its gain-matched plain-adaptive partner
# (adaptive_matched at the same Gamma and K_C: A-S's e_dot and e gains, issue 16); at Gamma = 0
# the matched run is plain adaptive again.
experiment_name: gain_sweep
report:
  name: gain-sweep
hydra:
  sweeper:
    params:
      controller: as,adaptive_matched
      controller.Gamma: 0,0.25,0.5,1.03,2,4
      controller.K_C: 0.5,1,2
      payload: none,one_kg
