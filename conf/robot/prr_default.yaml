# Paper Table 1 parameters on our assumed guide layout (SPEC 3.1; the paper gives none):
# guides on the sides of an equilateral triangle at d = 0.12 m, t_i = -90, 30, 150 deg;
# platform joints at the vertices of the a = 100 mm platform; all branches +1.
name: prr_default
side: 0.1                 # a (m), Table 1
link_length: 0.2          # L (m), Table 1
guide_distance: 0.12      # assumption
guide_angles: [-1.5707963267948966, 0.5235987755982988, 2.6179938779914944]  # -90, 30, 150 deg
branches: [1.0, 1.0, 1.0]
stroke_limits: null       # no stroke limits
platform_mass: 2.5        # kg, Table 1
platform_inertia: null    # null: m_P a^2 / 12 = 2.08e-3 kg m^2 (uniform plate; assumption)
link_mass: 0.2            # kg, Table 1
link_inertia: null        # null: m L^2 / 12 = 6.67e-4 kg m^2 (slender rod; assumption)
slider_mass: 0.2          # kg, Table 1
motor_inertia: 2.0e-5     # kg m^2, Table 1 (reflected: J_m (2 pi / l)^2 = 21.9 kg)
screw_lead: 0.006         # m, Table 1
viscous_friction: 1.3e-4  # kg/s, Table 1, as a force -f_v rho_dot on each slider
guide_singularity_threshold: 0.05     # min |d_i . u_i| / L
platform_singularity_threshold: 0.05  # min conditioning of the direct matrix
