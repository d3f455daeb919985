# Plain adaptive control: the A-S controller with Gamma = 0 (e* = e), so the only difference
# from controller=as is the synchronization error. Same gains as controller=as; K_C only
# scales the synchronization error eps that is logged for comparison.
defaults:
  - /schema/controller/adaptive@_here_
  - _self_
