# Plain adaptive control: the A-S controller with Gamma = 0 (e* = e), so the only difference
# from controller=as is the synchronization error.
name: adaptive
K_r: 18.0
K_e: 50.4
Gamma: 0.0
Lambda: 0.04
K_C: 1.0
