# Validation flume of Wei et al. (2016) as used in the paper's section 3: 16.7 m long, d = 0.30 m,
# H = 0.10 m, T = 1.9 s (linear wavelength 3.077 m).
# Its Ursell number H L^2 / d^3 = 35.1 lies beyond second-order Stokes theory (limit ~26):
# the summary's wave_scene.validity_warnings says so. The flume is kept at its experimental length.
case: waves
sph:
  alpha_visc: 0.003    # wave decay over 1.5 L: 4.6 % at the paper's 0.01, 1.9 % at 0.003 (benchmarks/RESULTS.md)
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
