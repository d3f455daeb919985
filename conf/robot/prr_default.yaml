# Paper Table 1 parameters on our assumed guide layout (SPEC 3.1; the paper gives none):
# guides on the sides of an equilateral triangle at d = 0.12 m, t_i = -90, 30, 150 deg;
# platform joints at the vertices of the a = 100 mm platform; all branches +1; no strokes.
# Every value is the schema's (prr_experiments/config/groups/robot.py: RobotConfig, whose
# defaults come from RobotParameters and RobotGeometry.default); `prr-run --cfg job` prints them.
# platform_inertia and link_inertia null: m_P a^2 / 12 (uniform plate) and m L^2 / 12
# (slender rod), our assumptions. The reflected rotor inertia J_m (2 pi / l)^2 is 21.9 kg.
defaults:
  - /schema/robot/prr_default@_here_
  - _self_
name: prr_default
