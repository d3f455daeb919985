# SLURM through submitit (optional extra: pip install "prr-experiments[slurm]"):
#   prr-run --multirun hydra/launcher=slurm hydra.launcher.partition=<yours> experiment=sync_benefit
# prr-run's launcher (hydra_plugins/prr_slurm_launcher): submitit's keys, plus progress on
# the submitting console, failed SLURM jobs recorded (job_failure.json), resume=true submitting
# only the missing jobs, and a prr-warm job ahead of the array. See docs/cluster.md.
# One run needs one core and well under 1 GB for a few seconds (a replicated run: seconds per
# replicate); array_parallelism bounds how many run at once.
defaults:
  - prr_slurm

timeout_min: 30
cpus_per_task: 1
mem_gb: 2
tasks_per_node: 1
nodes: 1
array_parallelism: 128
partition: null
# The submitting process polls squeue this often (s) for the progress line.
poll_s: 10
# One prr-warm job compiles the numeric core into the (shared) numba cache before the array.
warm_cache: true
# SLURM's default MaxArraySize is 1001: larger sweeps go as several arrays.
max_array_size: 1000
