# Sampled-data closed loop (SPEC 6). The paper states neither its sampling rate nor its
# integrator; 10 kHz with RK4 x 10 substeps is our default.
name: default
control_rate: 10000.0   # Hz; torque held between samples (zero-order hold)
substeps: 10            # RK4 steps per control period
integrator: rk4         # rk4 | scipy (adaptive DOP853 reference; slow)
settle_time: 0.01       # s simulated after the trajectory's end
duration: null          # s; overrides trajectory end + settle_time
torque_limit: null      # N*m motor saturation; null for none
divergence_speed: 100.0 # m/s: faster is a "diverged" run
plant: model           # model (ours) | mujoco (same mechanism in MuJoCo, RK4, one step per period)
initial_offset: [0.0, 0.0, 0.0]  # plant starts at rest at reference + offset (m, m, rad)
sensor:
  position_noise: 0.0   # m
  velocity_noise: 0.0   # m/s
  encoder_counts: 0     # per revolution; 0: no quantization
  velocity: exact       # exact | difference (of measured positions)
  seed: 0
