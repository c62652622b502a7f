case: waves
tank:
  length_m: 13.68806804804152
  height_m: 1.036
  water_depth_m: 0.448
  water_length_m: null
  x0_m: 0.0
  wall_layers: null
sph:
  dp: 0.0294
  coef_h: 1.6
  coef_sound: 10.0
  rho0_kg_m3: 1000.0
  gravity_m_s2: 9.81
  alpha_visc: 0.0
  visco_bound_factor: 1.0
  boundary_density: continuity
  density_diffusion: renormalized
  delta: 0.1
  density_gradient: separate_pass
  cfl: 0.2
  integrator: symplectic
  verlet_euler_every: 40
  shifting:
    enabled: true
    coefficient: -2.0
    free_surface_threshold: 1.9
paddle:
  kind: flap
  amplitude: 0.36514893265776854
  period_s: 1.8
  phase_rad: 0.0
  ramp_s: 3.6
  hinge_z_m: 0.0
  hinge_seal: true
waves:
  kind: regular
  height_m: 0.147
  period_s: 1.8
  gamma: 3.3
  components: 64
  seed: 0
  order: 2
  second_order_scale: 1.0
  generation_height_scale: 1.0
  paddle: flap
  ramp_periods: 2.0
  sizing: sized
  structure_distance_wavelengths: 2.0
  structure_to_damping_wavelengths: 1.0
  damping_length_wavelengths: 1.0
  damping_strength_per_s: 10.0
  height_over_dp: 5.0
  min_depth_over_dp: 10.0
  gauges_x_m: null
flaps:
  count: 1
  shape: rectangular
  x_m: null
  spacing_wavelengths: 1.0
  hinge_height_m: 0.135
  length_m: 0.31
  thickness_m: 0.0875
  ellipse_axis_m: 0.1
  inertia_hinge_kg_m2: null
  inertia_centre_kg_m2: null
  mass_kg: null
  angle_limit_rad: null
  hinge_seal: true
  initial_angle_rad: 0.0
  initial_omega_rad_s: 0.0
pto:
  damping:
  - 20.0
standing_wave:
  mode: 1
  amplitude_m: 0.005
checks:
  max_density_deviation: 0.1
  min_dt_fraction: 0.05
  wall_tolerance_dp: 1.0
  max_excluded_fraction: 0.001
settling:
  duration_s: 0.0
  relax_time_s: 0.05
run:
  duration_s: 20.54
  output_interval_s: 0.072
  tanks: 1
  block_steps: 32
  progress: false
  vtk_interval_s: 0.0
  vtk_times_s: null
  checkpoint_every_s: 60.0
  cuda_block_dim: 256
  cpu_threads: 0
  cells_per_support: 2
