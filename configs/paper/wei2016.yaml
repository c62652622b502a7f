# Validation flume of Wei et al. (2016) as used in the paper's section 3: 16.7 m long, d = 0.30 m,
# H = 0.10 m, T = 1.9 s (linear wavelength 3.077 m).
# Its Ursell number H L^2 / d^3 = 35.1 lies beyond second-order Stokes theory (limit ~26):
# the summary's wave_scene.validity_warnings says so. The flume is kept at its experimental length.
case: waves
sph:
  # The paper cases' scheme (benchmarks/RESULTS.md, "The new scheme on the GPU"): on the WC4 case at
  # H/dp 15 the wave loses 0.14 % of its height a wavelength (about 2 % with alpha 0.003 and coef_h 1.3)
  # and the flap's power is within 0.8 % of H/dp 20's (the old scheme: 7.7 %).
  alpha_visc: 0.0                # no artificial viscosity: density diffusion keeps the pressure smooth
  coef_h: 1.6                    # h = 2.26 dp: the standing wave's period within 0.12 % (1.3: 0.5-0.7 % fast)
  shifting:
    free_surface_threshold: 1.9  # the band just below the surface is not shifted: half the wave's loss
tank:
  water_depth_m: 0.30
waves:
  height_m: 0.10
  period_s: 1.9
  order: 2             # second-order flap signal (Schaffer 1996), although beyond its Ursell range
  paddle: flap
  sizing: experiment
  height_over_dp: 15
run:
  duration_s: 25.3     # the paper reads its gauge crest at t = 25.3 s
  output_interval_s: 0.076
