# SLURM through submitit (optional extra: pip install "prr-experiments[slurm]"):
#   prr-run --multirun hydra/launcher=slurm hydra.launcher.partition=<yours> experiment=sync_benefit
# One run needs one core and well under 1 GB for a few seconds; array_parallelism bounds how
# many run at once. See the hydra-submitit-launcher docs for every key.
defaults:
  - submitit_slurm

timeout_min: 30
cpus_per_task: 1
mem_gb: 2
tasks_per_node: 1
nodes: 1
array_parallelism: 128
partition: null
