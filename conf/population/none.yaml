# Every replicate is the robot of the config (the replicates differ only in their noises).
defaults:
  - /schema/population/none@_here_
  - _self_
