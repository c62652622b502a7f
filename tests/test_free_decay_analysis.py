"""Free-decay analysis of the first swing on an exact damped oscillator (no simulation)."""

import math

import numpy as np
import pytest

from solver.bodies.flap_power import first_swing


@pytest.mark.parametrize("zeta", [0.05, 0.1, 0.35])
def test_first_swing_recovers_period_and_damping(zeta):
    t = np.arange(0, 6, 0.005)
    wn = 2 * math.pi / 1.5
    wd = wn * math.sqrt(1 - zeta**2)
    theta = 0.1 * np.exp(-zeta * wn * t) * (np.cos(wd * t) + zeta / math.sqrt(1 - zeta**2) * np.sin(wd * t))
    r = first_swing(t, theta)
    assert r["natural_period_s"] == pytest.approx(2 * math.pi / wd, rel=1e-3)
    assert r["damping_ratio"] == pytest.approx(zeta, rel=0.02)


def test_overdamped_release_reports_nothing():
    t = np.linspace(0, 3, 301)
    assert first_swing(t, 0.1 * np.exp(-2 * t)) == {}
