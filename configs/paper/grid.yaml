# The paper's case grid (Cui, Chen & Dai, sections 2-4, Tables 1-3): 576 runs.
#   single flap: 4 shapes x 6 wave conditions x 6 PTO dampings                    = 144
#   dual flaps:  4 shapes x 6 wave conditions x 6 PTO dampings x 3 spacings       = 432
# Each run is configs/paper/wc<N>.yaml with the overrides of its axes (solver.running.grid expands this).
base: configs/paper/wc{wc}.yaml
axes:
  wc: [1, 2, 3, 4, 5, 6]
  flaps.shape: [rectangular, cylindrical, elliptical, diamond]
  pto.damping: [10, 20, 40, 60, 80, 100]   # N m s/rad per m of width
layouts:
  single:
    flaps.count: 1
  dual:
    flaps.count: 2
    flaps.spacing_wavelengths: [0.68, 1.0, 1.35]
