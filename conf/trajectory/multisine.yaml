# Persistently exciting multi-sine about (0, 0, 10 deg): axis j follows
# centre_j + sum_k A_jk (1 - cos(2 pi f0 h_jk t)); distinct frequencies per axis.
# amplitudes (m, m, rad: 6 and 3 mm, 12 and 6 deg), harmonics, base_frequency f0 2 Hz,
# duration 10 s.
defaults:
  - /schema/trajectory/multisine@_here_
  - _self_
