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
    - condition=train_nominal
    - experiment=robustness_train
    - arm=adaptive_paper
    - sim.replicates=3
    - report.enabled=False
  job:
    name: run
    chdir: false
    override_dirname: arm=adaptive_paper,condition=train_nominal,experiment=robustness_train,report.enabled=False,sim.replicates=3
    id: '1'
    num: 1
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
    output_dir: /work/main/tests/data/robustness-sweep/1
    choices:
      arm: adaptive_paper
      condition: train_nominal
      experiment: robustness_train
      mismatch: none
      actuator: ideal
      disturbance: none
      friction: none
      sim: default
      estimator: composite
      controller: adaptive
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
