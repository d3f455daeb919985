# Sampled-data closed loop (SPEC 6). The paper states neither its sampling rate nor its
# integrator; 10 kHz with RK4 steps of at most max_step (s, default 1e-4: one per period on the
# ideal plant, more with Coulomb/Stribeck/LuGre friction; sim/stepping.py) is our default.
# control_rate (Hz; torque held between samples), substeps (RK4 steps per period, overriding
# the derived number; null: derived), integrator rk4 | scipy (adaptive DOP853
# reference, slow), settle_time (s after the trajectory's end), duration (s; overrides
# trajectory end + settle_time), torque_limit (N*m; null: none), divergence_speed (m/s),
# plant model | mujoco, initial_offset (m, m, rad: the plant starts at rest off the
# reference), sensor: position_noise (m), velocity_noise (m/s), encoder_counts (per
# revolution; 0: none), velocity exact | difference, seed. replicates: runs of the same setup
# with seeds s .. s+N-1; threads: how many of them run at once on numba's threads (keep 1 under
# the joblib or SLURM launchers, which already run one job per core).
defaults:
  - /schema/sim/sim@_here_
  - _self_
name: default
