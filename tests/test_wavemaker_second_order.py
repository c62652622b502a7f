"""Second-order regular-wave generation (Schaffer 1996 formulation) against closed forms."""

import math

import numpy as np
import pytest

from solver.flume import wave_theory as wt
from solver.flume.wavemaker import evanescent_wavenumbers, second_order_stroke

CASES = [(0.147, 1.8, 0.448), (0.05, 1.2, 0.4), (0.10, 3.0, 0.5), (0.02, 0.8, 0.6)]


@pytest.mark.parametrize("H,T,d", CASES)
def test_far_field_flux_projection_is_madsen_1971(H, T, d):
    # Madsen's piston formula is the far-field (no local modes), depth-integrated-flux form.
    stroke, s2 = wt.madsen_piston_second_order(H, T, d)
    r = second_order_stroke(H, T, d, "piston", local_modes=0, projection="flux")
    amps, phases = r.sine_series()
    assert amps[0] == pytest.approx(stroke / 2, rel=1e-9)
    signed = amps[1] * math.cos(phases[1])  # Madsen's S2/2 may be negative: phase 0 or pi
    assert signed == pytest.approx(s2 / 2, rel=1e-6, abs=1e-12)
    assert abs(math.sin(phases[1])) < 1e-6


@pytest.mark.parametrize("paddle", ["piston", "flap"])
@pytest.mark.parametrize("H,T,d", CASES)
def test_first_order_part_is_biesel(paddle, H, T, d):
    kd = float(wt.wavenumber(T, d)) * d
    h_over_s = wt.piston_height_to_stroke(kd) if paddle == "piston" else wt.flap_height_to_stroke(kd)
    r = second_order_stroke(H, T, d, paddle, local_modes=50)
    assert abs(r.xi1) == pytest.approx(H / h_over_s / 2, rel=1e-9)


@pytest.mark.parametrize("paddle", ["piston", "flap"])
def test_local_modes_converge(paddle):
    # The second-order amplitude settles as local modes are added (0.5 % between 100 and 400 modes).
    H, T, d = 0.147, 1.8, 0.448
    a100 = second_order_stroke(H, T, d, paddle, local_modes=100).xi2
    a400 = second_order_stroke(H, T, d, paddle, local_modes=400).xi2
    assert abs(a100 - a400) < 5e-3 * abs(a400)


def test_local_modes_matter_for_the_flap():
    # For a flap the local modes change the answer at order one, so the far-field form is not enough.
    H, T, d = 0.147, 1.8, 0.448
    full = abs(second_order_stroke(H, T, d, "flap").xi2)
    far = abs(second_order_stroke(H, T, d, "flap", local_modes=0).xi2)
    assert abs(full - far) > 0.5 * full


def test_evanescent_roots_satisfy_dispersion():
    omega, h = 2 * math.pi / 1.8, 0.448
    kap = evanescent_wavenumbers(omega, h, 30)
    assert np.allclose(omega**2 + 9.81 * kap * np.tan(kap * h), 0, atol=1e-8)
    j = np.arange(1, 31)
    assert np.all((kap > (j - 0.5) * math.pi / h) & (kap < j * math.pi / h))


def test_bad_arguments_are_named():
    with pytest.raises(ValueError, match="paddle"):
        second_order_stroke(0.1, 1.8, 0.45, "wedge")
    with pytest.raises(ValueError, match="local_modes=0"):
        second_order_stroke(0.1, 1.8, 0.45, "piston", projection="flux")
