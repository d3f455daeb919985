robot:
  name: prr_default
  side: 0.1
  link_length: 0.2
  guide_distance: 0.12
  guide_angles:
  - -1.5707963267948966
  - 0.5235987755982988
  - 2.6179938779914944
  guide_points: null
  guide_directions: null
  platform_joints: null
  branches:
  - 1.0
  - 1.0
  - 1.0
  stroke_limits: null
  platform_mass: 2.5
  platform_inertia: null
  link_mass: 0.2
  link_inertia: null
  slider_mass: 0.2
  motor_inertia: 2.0e-05
  screw_lead: 0.006
  viscous_friction: 0.00013
  guide_singularity_threshold: 0.05
  platform_singularity_threshold: 0.05
payload:
  name: none
  mass: 0.0
  inertia: 0.0
  step_time: null
trajectory:
  name: paper
  speed: 0.2
controller:
  name: adaptive
  K_r: 18.0
  K_e: 50.4
  Lambda: 0.04
  K_C: 1.0
estimator:
  name: composite
  mode: composite
  estimated:
  - platform_mass
  - platform_inertia
  - slider_effective_mass
  filter_rate: 100.0
  forgetting: 0.5
  adaptation_rate: 20.0
  gain_bound_ratio: 10.0
  initial_gain: null
  coulomb_velocity: 0.001
sim:
  name: default
  control_rate: 10000.0
  max_step: 0.0001
  substeps: null
  integrator: rk4
  settle_time: 0.01
  duration: null
  torque_limit: 5.0
  divergence_speed: 100.0
  plant: model
  initial_offset:
  - 0.0
  - 0.0
  - 0.0
  replicates: 3
  rtol: 1.0e-10
  atol: 1.0e-12
  sensor:
    position_noise: 1.0e-06
    velocity_noise: 0.0001
    encoder_counts: 0
    velocity: exact
    seed: 0
    velocity_filter_rate: 2000.0
friction:
  name: none
disturbance:
  name: none
actuator:
  name: ideal
  delay_samples: 0
  torque_constant_error:
  - 0.0
  - 0.0
  - 0.0
  torque_noise: 0.0
  seed: 0
mismatch:
  name: none
output:
  figures: null
  timeseries: false
  all_replicates: false
  animation: false
report:
  enabled: false
  name: robustness-train
  out_root: reports
study:
  condition: train_nominal
  split: train
  description: nominal, paper move at 0.2x speed (100 ms; peak slider force 1009 N)
  arm: adaptive_paper
experiment_name: robustness_train
resume: false
objective: position_err_rms_mm
