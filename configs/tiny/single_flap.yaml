# Tiny smoke scene: one small rectangular flap in a short, coarse wave tank (seconds on a CPU).
# Not a paper case: depth, flap and wave are scaled down so that dp = 0.02 m resolves them at all.
# d = 0.2 m, H = 0.04 m, T = 0.8 s (L = 0.93 m); the flap's hinge is 0.05 m above the bed and its
# top 0.15 m above the hinge (still submerged), 0.06 m thick, centre of mass half-way up.
case: waves
tank:
  water_depth_m: 0.2
sph:
  dp: 0.02
  alpha_visc: 0.003
waves:
  height_m: 0.04
  period_s: 0.8
  order: 1
  paddle: flap
  structure_distance_wavelengths: 1.0
  ramp_periods: 1.0
flaps:
  count: 1
  shape: rectangular
  hinge_height_m: 0.05
  length_m: 0.14
  thickness_m: 0.06
  inertia_hinge_kg_m2: 0.004
  inertia_centre_kg_m2: 0.0015
pto:
  damping: [0.5]
run:
  duration_s: 2.0
  output_interval_s: 0.02
  progress: false
