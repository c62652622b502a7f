# Paper wave condition WC4 (Cui, Chen & Dai, Table 1): H = 0.147 m, T = 1.8 s, d = 0.448 m.
# Linear wavelength 3.422 m, kd = 0.823, H/L = 0.0430, Ursell number 19.1.
# No structure yet: the wave is measured at the structure position, 2 wavelengths from the paddle.
# Duration = ramp (2 T) + travel to the structure (2 L / c_g) + 2 T settling + 5 T measured.
case: waves
sph:
  alpha_visc: 0.003    # wave decay over 1.5 L: 4.6 % at the paper's 0.01, 1.9 % at 0.003 (benchmarks/RESULTS.md)
tank:
  water_depth_m: 0.448
waves:
  height_m: 0.147
  period_s: 1.8
  order: 2             # second-order flap signal (Schaffer 1996)
  paddle: flap
  sizing: sized        # 'experiment' keeps the 16.7 m flume of Wei et al. (2016)
  height_over_dp: 15   # provisional default resolution (H/dp); see benchmarks/RESULTS.md
run:
  duration_s: 20.54
  output_interval_s: 0.0720
