# prr-run: the paper's experiment by default (A-S on the paper's move, Table 1 parameters).
# Every value in SI units (m, rad, kg, s, N, N*m). Schemas: prr_experiments/config/groups/.
defaults:
  - config_schema
  - robot: prr_default
  - payload: none
  - trajectory: paper
  - controller: as
  - estimator: composite
  - sim: default
  - friction: none
  - disturbance: none
  - actuator: ideal
  - mismatch: none
  - population: none  # robots: each replicate a robot of its own (SPEC 16)
  - tracking: none    # mlflow: every run logged to MLflow too (README, "Track runs in MLflow")
  - _self_
  - experiment: null
  - condition: null  # a robustness-study condition (conf/condition)
  - arm: null        # a study's controller arm (conf/arm)
  # prr-run's sweeper: the whole sweep checked first (every option composed once), one
  # composition per distinct combination of config-group choices
  # (conf/hydra/sweeper/prr.yaml; README, "Sweeps").
  - override hydra/sweeper: prr

experiment_name: paper
# Metric returned to sweepers (a key of metrics.json).
objective: position_err_rms_mm
# Sweeps: resume=true skips jobs that already have a metrics.json (rerun a killed sweep with
# the same overrides and hydra.sweep.dir=<its directory>).
resume: false
output:
  figures: null      # null: per-run figures for single runs, none inside sweeps
  timeseries: true
  animation: false   # mechanism.gif (mechanism.mp4 too when ffmpeg is installed)
report:
  enabled: true      # end-of-sweep report
  name: null         # null: sweep-<sweep directory name>
  out_root: reports

hydra:
  run:
    dir: outputs/runs/${now:%Y-%m-%d_%H-%M-%S}_${controller.name}
  sweep:
    # Microseconds: two sweeps started in the same second never share a directory.
    dir: outputs/sweeps/${now:%Y-%m-%d_%H-%M-%S-%f}
    subdir: ${hydra.job.num}
  job:
    chdir: false
  callbacks:
    sweep:
      _target_: prr_experiments.cli.callbacks.SweepCallback
  help:
    app_name: prr-run
    header: |
      prr-run: simulate a P-R-R planar parallel manipulator under adaptive synchronization
      (A-S), plain adaptive or PD control, as in "Adaptive Synchronization Control of a Planar
      Parallel Manipulator". With no arguments it runs the paper's experiment and prints our
      results beside the paper's Table 2.
    footer: |
      Examples:
        prr-run controller=pd sim.control_rate=20000
        prr-run payload=one_kg estimator=oracle
        prr-run --multirun controller=as,adaptive,pd sim.control_rate=5000,10000,20000
      Outputs go to outputs/runs/<timestamp>_<controller>/ (sweeps: outputs/sweeps/...).
      Powered by Hydra (https://hydra.cc); use --hydra-help for Hydra's own options.
    template: |
      ${hydra.help.header}
      == Config groups ==
      Choose one option of each group (group=option):

      ${prr_config_groups:}

      == Config ==
      Override anything (key=value), e.g. controller.K_r=20:

      $CONFIG

      ${hydra.help.footer}
