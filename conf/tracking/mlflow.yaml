# Every run logged to MLflow (pip install "prr-experiments[tracking]"): its flattened config as
# params, the numbers of its metrics.json as metrics (a replicated run's medians and intervals
# too), its status and reason as tags, its figures and metrics.json as artifacts. A sweep is one
# parent run with a child per job. A tracking failure is one warning line; the run goes on.
#   uri         null: MLFLOW_TRACKING_URI, else the file store mlruns/ in the working directory
#   experiment  null: the run's experiment_name
defaults:
  - /schema/tracking/mlflow@_here_
  - _self_
