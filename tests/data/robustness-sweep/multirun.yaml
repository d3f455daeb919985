hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${controller.name}
  sweep:
    dir: tests/data/robustness-sweep
    subdir: ${hydra.job.num}
  launcher:
    _target_: hydra._internal.core_plugins.basic_launcher.BasicLauncher
  sweeper:
    _target_: hydra._internal.core_plugins.basic_sweeper.BasicSweeper
    max_batch_size: null
    params:
      condition: train_nominal,train_step_leg1,train_step_all,train_coulomb_unequal,train_platform_mass,train_lag,train_sensing,train_payload_1kg
  help:
    app_name: prr-run
    header: 'prr-run: simulate a P-R-R planar parallel manipulator under adaptive
      synchronization

      (A-S), plain adaptive or PD control, as in "Adaptive Synchronization Control
      of a Planar

      Parallel Manipulator". With no arguments it runs the paper''s experiment and
      prints our

      results beside the paper''s Table 2.

      '
    footer: "Examples:\n  prr-run controller=pd sim.control_rate=20000\n  prr-run\
      \ payload=one_kg estimator=oracle\n  prr-run --multirun controller=as,adaptive,pd\
      \ sim.control_rate=5000,10000,20000\nOutputs go to outputs/runs/<timestamp>_<controller>/\
      \ (sweeps: outputs/sweeps/...).\nPowered by Hydra (https://hydra.cc); use --hydra-help\
      \ for Hydra's own options.\n"
    template: '${hydra.help.header}

      == Config groups ==

      Choose one option of each group (group=option):


      ${prr_config_groups:}


      == Config ==

      Override anything (key=value), e.g. controller.K_r=20:


      $CONFIG


      ${hydra.help.footer}

      '
  hydra_help:
    template: 'Hydra (${hydra.runtime.version})

      See https://hydra.cc for more info.


      == Flags ==

      $FLAGS_HELP


      == Configuration groups ==

      Compose your configuration from those groups (For example, append hydra/job_logging=disabled
      to command line)


      $HYDRA_CONFIG_GROUPS


      Use ''--cfg hydra'' to Show the Hydra config.

      '
    hydra_help: ???
  hydra_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][HYDRA] %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
    root:
      level: INFO
      handlers:
      - console
    loggers:
      logging_example:
        level: DEBUG
    disable_existing_loggers: false
  job_logging:
    version: 1
    formatters:
      simple:
        format: '[%(asctime)s][%(name)s][%(levelname)s] - %(message)s'
    handlers:
      console:
        class: logging.StreamHandler
        formatter: simple
        stream: ext://sys.stdout
      file:
        class: logging.FileHandler
        formatter: simple
        filename: ${hydra.runtime.output_dir}/${hydra.job.name}.log
    root:
      level: INFO
      handlers:
      - console
      - file
    disable_existing_loggers: false
  env: {}
  mode: MULTIRUN
  searchpath: []
  callbacks:
    sweep:
      _target_: prr_experiments.cli.callbacks.SweepCallback
  output_subdir: .hydra
  overrides:
    hydra:
    - hydra.sweep.dir=tests/data/robustness-sweep
    - hydra.mode=MULTIRUN
    task:
    - experiment=robustness_train
    - condition=train_nominal,train_step_leg1
    - arm=as_paper,adaptive_paper,matched_paper,pd_default
    - sim.replicates=3
    - report.enabled=false
  job:
    name: run
    chdir: false
    override_dirname: arm=as_paper,adaptive_paper,matched_paper,pd_default,condition=train_nominal,train_step_leg1,experiment=robustness_train,report.enabled=false,sim.replicates=3
    id: ???
    num: ???
    config_name: config
    env_set: {}
    env_copy: []
    config:
      override_dirname:
        kv_sep: '='
        item_sep: ','
        exclude_keys: []
  runtime:
    version: 1.3.8
    version_base: '1.3'
    cwd: /work/main
    config_sources:
    - path: hydra.conf
      schema: pkg
      provider: hydra
    - path: prr_experiments.conf
      schema: pkg
      provider: main
    - path: ''
      schema: structured
      provider: schema
    output_dir: ???
    choices:
      arm: null
      condition: null
      experiment: robustness_train
      mismatch: none
      actuator: ideal
      disturbance: none
      friction: none
      sim: default
      estimator: composite
      controller: as
      trajectory: paper
      payload: none
      robot: prr_default
      hydra/env: default
      hydra/callbacks: null
      hydra/job_logging: default
      hydra/hydra_logging: default
      hydra/hydra_help: default
      hydra/help: default
      hydra/sweeper: basic
      hydra/launcher: basic
      hydra/output: default
  verbose: false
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
  speed: 1.0
controller:
  name: as
  K_r: 18.0
  K_e: 50.4
  Gamma: 1.03
  Lambda: 0.04
  K_C: 1.0
  variant: printed
  accel_estimate: desired
  accel_filter_rate: 10000.0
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
  condition: null
  split: null
  description: null
  arm: null
experiment_name: robustness_train
resume: false
objective: position_err_rms_mm
