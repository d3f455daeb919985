# Payload at the platform's centroid, in the true plant only: the controllers start from the
# nominal (payload-free) parameters, which is the paper's parametric uncertainty.
name: one_kg
mass: 1.0         # kg
inertia: 0.0     # kg m^2 about the centroid
step_time: null  # s; null: present from the start
