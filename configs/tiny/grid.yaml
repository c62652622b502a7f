# A tiny grid on the CPU-sized scene configs/tiny/single_flap.yaml (owsc sweep; about 35 s on a 2-core CPU):
#   2 layouts (one flap; two flaps 0.5 L apart) x 2 PTO dampings = 4 cases, 2 batches of 2 tanks.
# run.duration_s = 0.9 s holds one whole wave period (T = 0.8 s) after the first control interval: a smoke
# test of the machinery, ending before the paddle's waves reach the flaps (about 1.2 s), so the powers are
# those of the start-up sloshing. --set run.duration_s=2 lets the waves arrive (2.4x the simulated time).
base: configs/tiny/single_flap.yaml
axes:
  pto.damping: [0.5, 2.0]   # N m s/rad per m of width
layouts:
  single:
    flaps.count: 1
    run.duration_s: 0.9
  dual:
    flaps.count: 2
    flaps.spacing_wavelengths: 0.5
    run.duration_s: 0.9
