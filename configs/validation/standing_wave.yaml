# Closed-tank standing wave, first mode (issue 23): L = 0.5 m, d = 0.25 m (kd = pi/2), a = 5 mm (ka = 0.03),
# started from the linear velocity field with a flat surface; T = 0.836 s by omega^2 = g k tanh(k d).
# 20 particles over the depth here (the CPU test also runs 30); finer resolutions: --set sph.dp=...
case: standing_wave
tank:
  length_m: 0.5
  height_m: 0.4
  water_depth_m: 0.25
sph:
  dp: 0.0125
  alpha_visc: 0.003
standing_wave:
  mode: 1
  amplitude_m: 0.005
run:
  duration_s: 2.6      # 3 periods
  output_interval_s: 0.01
  progress: false
