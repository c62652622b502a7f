# Paper wave condition WC3 (Cui, Chen & Dai, Table 1): H = 0.138 m, T = 1.58 s, d = 0.448 m.
# Linear wavelength 2.912 m, kd = 0.967, H/L = 0.0474, Ursell number 13.0.
# No structure yet: the wave is measured at the structure position, 2 wavelengths from the paddle.
# Duration = ramp (2 T) + travel to the structure (2 L / c_g) + 2 T settling + 5 T measured.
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
  water_depth_m: 0.448
waves:
  height_m: 0.138
  period_s: 1.58
  order: 2             # second-order flap signal (Schaffer 1996)
  paddle: flap
  sizing: sized        # 'experiment' keeps the 16.7 m flume of Wei et al. (2016)
  height_over_dp: 15   # provisional default resolution (H/dp); see benchmarks/RESULTS.md
checks:
  # A held flap (high PTO damping) overtopped by the waves it reflects throws spray and slams. In the grid's
  # first H100 calls (benchmarks/RESULTS.md, "The grid's cost checks and the paper grid in pieces") such
  # particles left the density band late in 12 of the 42 WC1/WC2 cases run (nu 40-100; one rose above the
  # walls). They are excluded (frozen, out of every sum: DualSPHysics' RhopOut) up to 0.1 % of a tank's fluid
  # (55-83 particles a single-flap tank at H/dp 15); one more stops the case as diverged.
  max_excluded_fraction: 0.001
run:
  duration_s: 18.24
  output_interval_s: 0.0632
