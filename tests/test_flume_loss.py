"""The progressive wave's height loss along the flume at two resolutions (issue 23, item 1), CPU.

configs/validation/progressive_wave.yaml: the coarse scene of tests/test_waves_run.py at alpha 0.003,
run 2 s longer so that the profile gauges up to the damping zone see two periods after their wave's
arrival, and the same coarse scene with the paper configs' wave scheme. About 8 minutes of one core,
the suite's longest test.
"""

import math
from pathlib import Path

from solver.config import load_config
from solver.running.runner import run_case

ROOT = Path(__file__).resolve().parents[1]


def _wave_scheme():
    """The paper configs' wave scheme (no artificial viscosity, the wider kernel, the band just below the
    surface left unshifted), read from configs/paper/wc4.yaml so that the test follows the configs."""
    sph = load_config(str(ROOT / "configs/paper/wc4.yaml")).sph
    return [f"sph.alpha_visc={sph.alpha_visc}", f"sph.coef_h={sph.coef_h}",
            f"sph.shifting.free_surface_threshold={sph.shifting.free_surface_threshold}"]


def _flume(tmp_path, name, dp, extra=()):
    return run_case(load_config(str(ROOT / "configs/validation/progressive_wave.yaml"), [f"sph.dp={dp}", *extra]),
                    tmp_path / name)


def test_progressive_wave_loss_falls_with_resolution(tmp_path):
    """The incident wave's height loss per wavelength along the flume (profile gauges L/2 to 1.75 L, the
    reflected wave separated out), against inviscid linear theory's zero, at H/dp 2 and 3 (dp 0.02 and
    0.0133 m; configs/validation/progressive_wave.yaml, alpha 0.003; about 90 and 280 s on one core).
    The artificial viscosity alone (nu = alpha h c0 / 8, amplitude decay 2 nu k^2 / c_g in x) accounts
    for 2.3 % and 1.5 % a wavelength. Measured when this test was written (surface / volume gauge):
    15.6 / 15.2 % at H/dp 2, 7.6 / 7.0 % at H/dp 3 (benchmarks/RESULTS.md, "The progressive wave's loss
    at H/dp 2 and 3"). The bounds: the coarse loss below 20 %, the finer at most 0.7 of it (measured
    0.49 / 0.46). The paper configs' wave scheme at H/dp 2 (about 100 s more) loses less: 9.7 / 10.1 %,
    0.62 / 0.67 of the default's (at H/dp 3, not run here, 2.9 / 2.9 %); the bound is 0.8 of it."""
    coarse, fine = _flume(tmp_path, "coarse", 0.02), _flume(tmp_path, "fine", 0.02 / 1.5)
    wave_scheme = _flume(tmp_path, "wave_scheme", 0.02, _wave_scheme())
    for s in (coarse, fine, wave_scheme):
        assert not s["diverged"]
        assert s["profile"]["height_loss_span_m"][1] > 1.7 * s["wave_scene"]["wavelength_m"]
    for key in ("height_loss_per_wavelength", "height_loss_per_wavelength_volume"):
        loss = [s["profile"][key] for s in (coarse, fine)]
        assert all(math.isfinite(v) and v > 0 for v in loss), loss
        assert loss[0] < 0.20, loss
        assert loss[1] < 0.7 * loss[0], loss
        assert wave_scheme["profile"][key] < 0.8 * loss[0], (wave_scheme["profile"][key], loss[0])
