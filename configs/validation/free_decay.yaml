# Free decay of the paper's rectangular flap in still water (issue 4, check 7): the flap starts
# turned by 0.1 rad (fluid at rest) with no PTO and is let go. Depth 0.448 m (WC3/WC4: the flap top is
# 3 mm below the surface). The tank is 8 m long with the flap in the middle, so its radiated waves
# take ~8 s to come back from the end walls. Compare with solver.bodies.flap_theory.free_decay_estimate.
case: free_decay
tank:
  length_m: 8.0
  height_m: 0.7
  water_depth_m: 0.448
sph:
  dp: 0.005
  alpha_visc: 0.003
flaps:
  count: 1
  shape: rectangular
  x_m: [4.0]
  initial_angle_rad: 0.1
pto:
  damping: [0.0]
run:
  duration_s: 8.0
  output_interval_s: 0.01
