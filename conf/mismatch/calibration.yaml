# The controller's geometry is off: each guide's direction rotated by guide_angle_offsets (rad),
# link_length_error (m) added to L, platform_joint_errors (m) added to each b_i. random: true
# adds uniform errors within angle_spread (0.5 deg), length_spread and joint_spread (0.5 mm),
# per replicate, from seed.
defaults:
  - /schema/mismatch/calibration@_here_
  - _self_
