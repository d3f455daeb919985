# Persistently exciting multi-sine about (0, 0, 10 deg): axis j follows
# centre_j + sum_k A_jk (1 - cos(2 pi f0 h_jk t)); distinct frequencies per axis.
name: multisine
kind: multisine
multisine_centre: [0.0, 0.0, 0.17453292519943295]
amplitudes: [[0.006, 0.003], [0.006, 0.003], [0.20943951, 0.10471976]]  # m, m, rad (12, 6 deg)
harmonics: [[1.0, 3.0], [2.0, 5.0], [1.5, 4.0]]
base_frequency: 2.0   # Hz
duration: 10.0        # s
speed: 1.0
