# No experiment tracker: a run writes its own files only, and MLflow is not even imported.
defaults:
  - /schema/tracking/none@_here_
  - _self_
