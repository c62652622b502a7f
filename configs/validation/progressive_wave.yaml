# Progressive regular wave without structure (issue 23): its height loss per wavelength along the flume.
# d = 0.2 m, H = 0.04 m, T = 0.8 s (L = 0.888 m, kd = 1.42, H/L = 0.045), first-order flap paddle; the tank
# is sized 1 L to the structure gauge, 1 L on, then a 1.5 L damping zone. dp 0.02 m is H/dp 2 (the CPU
# test also runs dp 0.0133); 8.5 s lets the profile gauges up to 1.75 L see two periods after arrival.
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
run:
  duration_s: 8.5
  output_interval_s: 0.04
  progress: false
