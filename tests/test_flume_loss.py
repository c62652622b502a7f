"""The progressive wave's height loss along the flume (issue 23, item 1), CPU.

configs/validation/progressive_wave.yaml: the coarse scene of tests/test_waves_run.py at alpha 0.003,
run 2 s longer so that the profile gauges up to the damping zone see two periods after their wave's
arrival, and the same coarse scene with the paper configs' wave scheme. H/dp 2 is the coarsest this
scene allows (waves.min_depth_over_dp = 10 rows in its 0.2 m depth).

The suite runs the coarse scene with both schemes (about 6 minutes of a 2-core host). The loss at a
second resolution, H/dp 3 (7-11 minutes more by the host's load, two thirds of this module's time), is marked `slow`
and left out of the suite: `python -m pytest -m slow` runs it. The suite keeps a check that the
scheme's dissipation falls with resolution in tests/test_standing_wave.py (d/dp 20 and 30).
"""

import math
from pathlib import Path

import pytest

from solver.config import load_config
from solver.running.runner import run_case

ROOT = Path(__file__).resolve().parents[1]

# Measured when these tests were written (surface / volume gauge; benchmarks/RESULTS.md, "The progressive
# wave's loss at H/dp 2 and 3"): 15.6 / 15.2 % a wavelength at H/dp 2 with the default scheme.
COARSE_LOSS_BOUND = 0.20


def _wave_scheme():
    """The paper configs' wave scheme (no artificial viscosity, the wider kernel, the band just below the
    surface left unshifted), read from configs/paper/wc4.yaml so that the test follows the configs."""
    sph = load_config(str(ROOT / "configs/paper/wc4.yaml")).sph
    return [f"sph.alpha_visc={sph.alpha_visc}", f"sph.coef_h={sph.coef_h}",
            f"sph.shifting.free_surface_threshold={sph.shifting.free_surface_threshold}"]


def _flume(tmp_path, name, dp, extra=()):
    return run_case(load_config(str(ROOT / "configs/validation/progressive_wave.yaml"), [f"sph.dp={dp}", *extra]),
                    tmp_path / name)


def _losses(summary):
    """The loss per wavelength from the surface and the volume gauges, after the run's own checks."""
    assert not summary["diverged"]
    assert summary["profile"]["height_loss_span_m"][1] > 1.7 * summary["wave_scene"]["wavelength_m"]
    loss = [summary["profile"][key] for key in ("height_loss_per_wavelength", "height_loss_per_wavelength_volume")]
    assert all(math.isfinite(v) and v > 0 for v in loss), loss
    return loss


def test_progressive_wave_loss_is_bounded_and_the_wave_scheme_loses_less(tmp_path):
    """The incident wave's height loss per wavelength along the flume (profile gauges L/2 to 1.75 L, the
    reflected wave separated out), against inviscid linear theory's zero, at H/dp 2 (dp 0.02 m, alpha
    0.003; about 90 s on one core). The artificial viscosity alone (nu = alpha h c0 / 8, amplitude decay
    2 nu k^2 / c_g in x) accounts for 2.3 % a wavelength; measured 15.6 / 15.2 %, bound 20 %. The paper
    configs' wave scheme at the same H/dp (about 100 s) loses less: 9.7 / 10.1 %, 0.62 / 0.67 of the
    default's (re-measured when the H/dp 3 run became its own test: the same figures); the bound is 0.8 of it."""
    coarse = _losses(_flume(tmp_path, "coarse", 0.02))
    wave_scheme = _losses(_flume(tmp_path, "wave_scheme", 0.02, _wave_scheme()))
    for default, scheme in zip(coarse, wave_scheme, strict=True):
        assert default < COARSE_LOSS_BOUND, coarse
        assert scheme < 0.8 * default, (wave_scheme, coarse)


@pytest.mark.slow
def test_progressive_wave_loss_falls_with_resolution(tmp_path):
    """The same loss at H/dp 2 and 3 (dp 0.02 and 0.0133 m; about 90 and 280 s on one core; the viscosity
    alone 2.3 % and 1.5 % a wavelength). Measured: 15.6 / 15.2 % at H/dp 2, 7.6 / 7.0 % at H/dp 3, the finer
    0.49 / 0.46 of the coarser; the bound is 0.7 of it. (The wave scheme at H/dp 3, not run here: 2.9 / 2.9 %.)"""
    coarse, fine = _losses(_flume(tmp_path, "coarse", 0.02)), _losses(_flume(tmp_path, "fine", 0.02 / 1.5))
    for c, f in zip(coarse, fine, strict=True):
        assert c < COARSE_LOSS_BOUND, coarse
        assert f < 0.7 * c, (fine, coarse)
