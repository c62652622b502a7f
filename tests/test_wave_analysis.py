"""Gauge-record analysis on synthetic records with known answers."""

import math

import numpy as np
import pytest

from solver.flume import analysis as wa
def _field(x, t, a_i, a_r, k, w, phase_r=0.7):
    return a_i * np.cos(w * t - k * x) + a_r * np.cos(w * t + k * x + phase_r)


def test_harmonic_fit_recovers_amplitudes_and_mean():
    T = 1.4
    w = 2 * math.pi / T
    t = np.arange(0, 6 * T, T / 37)
    eta = 0.003 + 0.05 * np.cos(w * t - 0.4) + 0.01 * np.cos(2 * w * t + 1.1)
    a0, A = wa.harmonic_fit(t, eta, T)
    assert a0 == pytest.approx(0.003, abs=1e-12)
    assert abs(A[0]) == pytest.approx(0.05) and np.angle(A[0]) == pytest.approx(-0.4)
    assert abs(A[1]) == pytest.approx(0.01) and np.angle(A[1]) == pytest.approx(1.1)
    assert abs(A[2]) < 1e-12


def test_zero_crossing_heights_and_periods():
    T, H = 1.26, 0.114
    t = np.arange(0, 10 * T, T / 200)
    eta = H / 2 * np.sin(2 * math.pi * t / T + 0.3)
    heights, periods = wa.zero_up_crossing(t, eta)
    assert len(heights) >= 8
    np.testing.assert_allclose(heights, H, rtol=1e-3)
    np.testing.assert_allclose(periods, T, rtol=1e-6)


@pytest.mark.parametrize("n_gauges", [2, 3])
def test_reflection_separates_incident_and_reflected(n_gauges):
    L, T = 2.91, 1.58
    k, w = 2 * math.pi / L, 2 * math.pi / T
    x = np.array([5.0, 5.0 + L / 10, 5.0 + L / 4])[:n_gauges]
    t = np.arange(0, 8 * T, T / 50)
    amps = [wa.harmonic_fit(t, _field(xm, t, 0.069, 0.0069, k, w), T)[1][0] for xm in x]
    r = wa.reflection(x, amps, k)
    assert r["incident_amplitude_m"] == pytest.approx(0.069, rel=1e-9)
    assert r["reflection_coefficient"] == pytest.approx(0.1, rel=1e-8)


def test_wavenumber_from_phase_of_a_progressive_wave():
    L, T = 3.42, 1.8
    k, w = 2 * math.pi / L, 2 * math.pi / T
    x = np.linspace(6.0, 7.5, 4)
    t = np.arange(0, 6 * T, T / 40)
    amps = [wa.harmonic_fit(t, _field(xm, t, 0.07, 0.0, k, w), T)[1][0] for xm in x]
    assert wa.wavenumber_from_phase(x, amps) == pytest.approx(k, rel=1e-9)


def test_whole_period_window():
    t = np.arange(0, 10, 0.01)
    m = wa.whole_periods_window(t, 1.5, 2.2, 9.5)
    span = t[m][-1] - t[m][0] + 0.01
    assert span == pytest.approx(4 * 1.5, abs=0.011)


def test_height_loss_per_wavelength_of_a_decaying_wave(monkeypatch):
    """A progressive wave losing 3 % of its height per wavelength, with a 5 % reflected wave on top:
    the fit of log H over the profile gauges recovers the loss within 0.5 points and the wavelength."""
    from types import SimpleNamespace

    L, T = 2.0, 1.2
    k, w = 2 * np.pi / L, 2 * np.pi / T
    xs = np.arange(0.25 * L, 3.0 * L, 0.25 * L)
    scene = SimpleNamespace(period_s=T, wavelength_m=L, depth_m=0.5, height_m=0.1, profile_gauges_x_m=list(xs))
    monkeypatch.setattr(wa, "arrival_time_s", lambda sc, x: 0.0)
    t = np.arange(0.0, 12 * T, T / 50)
    amp = 0.05 * 0.97 ** (xs / L)
    eta = amp * np.cos(k * xs - w * t[:, None]) + 0.05 * amp * np.cos(k * xs + w * t[:, None])
    prof = wa.height_profile(t, eta, eta, scene)
    assert prof["height_loss_per_wavelength"] == pytest.approx(0.03, abs=0.005)
    assert prof["height_loss_per_wavelength_volume"] == pytest.approx(0.03, abs=0.005)
    assert prof["wavelength_m"] == pytest.approx(L, rel=0.01)
