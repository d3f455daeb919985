# The controller's nominal parameters are the plant's times a factor each (platform_mass,
# platform_inertia, link_mass, link_inertia, slider_effective_mass, viscous_friction; 1 = exact).
# One parameter at a time is the standard robustness sweep, e.g. mismatch.platform_mass=0.8.
# random: true draws every factor per replicate, times 1 + U(-spread, spread), from seed.
defaults:
  - /schema/mismatch/parameters@_here_
  - _self_
