"""A coarse, short regular-wave run on the CPU (3e7 particle-steps, ~1.5 min on one core).

H = 0.04 m, T = 0.8 s, d = 0.2 m, dp = 0.02 m: H/dp = 2, far coarser than a real run, so the
tolerances are loose and stated here; the accuracy table at the default resolution comes from the
GPU (benchmarks/RESULTS.md). Measured when this test was written: height -21 % at one wavelength
from the flap (surface gauge; -29 % by the volume gauge), wavelength +1.1 %, reflection 6 %; the
surface gauge's mean level sits 7 mm high while the volume gauge's stays within 1 mm of rest.
The wavelength from the profile gauges' phase slope is the noisiest reading at H/dp 2: it moved
between +3.7 and +5.9 % under changes that leave a resolved run alone (CFL 0.20 / 0.21, the density
gradient of the step or of the step before), hence its 8 % bound.
"""

from pathlib import Path

import pytest

from solver.config import load_config
from solver.running.runner import run_case

ROOT = Path(__file__).resolve().parents[1]

# configs/validation/progressive_wave.yaml (tests/test_flume_loss.py) at the default alpha 0.01, 2 s shorter.
SCENE = "configs/validation/progressive_wave.yaml"
OVERRIDES = ["sph.alpha_visc=0.01", "run.duration_s=6.5"]


def test_coarse_flap_waves(tmp_path):
    s = run_case(load_config(str(ROOT / SCENE), OVERRIDES), tmp_path)
    assert not s["diverged"]
    sc = s["wave_scene"]
    assert sc["tank_length_m"] == pytest.approx(3.5 * sc["wavelength_m"])  # 1 L + 1 L + 1.5 L damping
    assert s["analysis_periods"] >= 2
    assert abs(s["wave_height_error"]) < 0.30
    assert abs(s["wavelength_error"]) < 0.03
    assert s["reflection_coefficient"] < 0.10
    assert s["second_harmonic_ratio"] < 0.2
    assert abs(s["mean_level_structure_volume_m"]) < 0.003  # no water appears or vanishes at the gauge
    assert abs(s["wave_height_error_volume"]) < 0.40
    # Height along the tank: gauges every L/4 up to the damping zone, each analysed after its own arrival.
    prof = s["profile"]
    assert len(prof["x_m"]) >= 3 and all(0.5 < h / 0.04 < 1.2 for h in prof["height_m"])
    assert abs(s["wavelength_profile_error"]) < 0.08
