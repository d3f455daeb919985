# A 1 kg payload added at t = 10 ms (mid-move), in the true plant only.
name: step_one_kg
mass: 1.0
inertia: 0.0
step_time: 0.01
