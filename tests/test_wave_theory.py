"""Wave theory against exact identities and published values."""

import math
import warnings

import numpy as np
import pytest

from solver.flume import wave_theory as wt
KD = np.array([0.5, 0.75, 1.0, 1.5, 2.0, 3.0])


def test_biesel_transfer_functions_match_published_values():
    np.testing.assert_allclose(wt.flap_height_to_stroke(KD), [0.2547, 0.3892, 0.5281, 0.8032, 1.0412, 1.3495], atol=5e-5)
    np.testing.assert_allclose(wt.piston_height_to_stroke(KD), [0.4993, 0.7453, 0.9818, 1.3931, 1.6816, 1.9326], atol=5e-5)
    # Deep-water limits: piston -> 2, flap -> 2 (1 - 1/kd) -> 2.
    assert wt.piston_height_to_stroke(20.0) == pytest.approx(2.0, rel=1e-6)
    assert wt.flap_height_to_stroke(200.0) == pytest.approx(2 * (1 - 1 / 200.0), rel=1e-3)


@pytest.mark.parametrize("T, d", [(1.26, 0.358), (1.8, 0.448), (2.0, 0.538), (1.9, 0.30), (0.5, 5.0), (20.0, 1.0)])
def test_dispersion_relation_is_solved(T, d):
    k = wt.wavenumber(T, d)
    omega = 2 * math.pi / T
    assert 9.81 * k * math.tanh(k * d) == pytest.approx(omega**2, rel=1e-12)


def test_paper_wavelengths():
    # Table 1 / DESIGN.md: linear wavelengths of WC1..WC6.
    T = np.array([1.26, 1.42, 1.58, 1.80, 1.90, 2.00])
    d = np.array([0.358, 0.358, 0.448, 0.448, 0.538, 0.538])
    np.testing.assert_allclose(wt.wavelength(T, d), [2.00, 2.34, 2.91, 3.42, 3.93, 4.18], atol=0.006)


def test_limits_and_group_velocity():
    # Deep water: L = g T^2 / (2 pi), cg = c / 2; shallow: c = sqrt(g d) = cg.
    assert wt.wavelength(1.0, 50.0) == pytest.approx(9.81 / (2 * math.pi), rel=1e-9)
    assert wt.group_velocity(1.0, 50.0) == pytest.approx(wt.celerity(1.0, 50.0) / 2, rel=1e-9)
    assert wt.celerity(200.0, 0.1) == pytest.approx(math.sqrt(9.81 * 0.1), rel=1e-4)
    # cg = d omega / dk, checked by finite differences of the dispersion relation.
    d, T = 0.448, 1.8
    k = wt.wavenumber(T, d)
    omega = lambda kk: math.sqrt(9.81 * kk * math.tanh(kk * d))
    dk = 1e-6 * k
    assert wt.group_velocity(T, d) == pytest.approx((omega(k + dk) - omega(k - dk)) / (2 * dk), rel=1e-7)


def test_energy_flux_equals_energy_times_group_velocity():
    H, T, d = 0.147, 1.8, 0.448
    assert wt.energy_flux(H, T, d) == pytest.approx(1000 * 9.81 * H**2 / 8 * wt.group_velocity(T, d), rel=1e-12)


def test_stokes_second_order_surface():
    H, T, d = 0.114, 1.26, 0.358
    x = np.linspace(0, wt.wavelength(T, d), 2001)
    eta = wt.stokes2_elevation(x, 0.0, H, T, d)
    assert np.mean(eta[:-1]) == pytest.approx(0.0, abs=1e-9)
    assert eta.max() - eta.min() == pytest.approx(H, rel=1e-3)
    assert eta.max() > H / 2 > -eta.min()  # sharper crests, flatter troughs


def test_madsen_second_order_piston():
    H, T, d = 0.1, 2.0, 0.5
    stroke, s2 = wt.madsen_piston_second_order(H, T, d)
    kd = wt.wavenumber(T, d) * d
    assert stroke == pytest.approx(H / wt.piston_height_to_stroke(kd))
    # Madsen's correction: S2/2 = H^2/(32 d) (3 cosh kd / sinh^3 kd - 2/m1), positive in shallow water.
    assert s2 > 0 and s2 < stroke


def test_validity_warnings():
    with pytest.warns(UserWarning, match="Ursell"):
        v = wt.check_validity(0.10, 1.9, 0.30)  # Wei et al. (2016) case
    assert 30 < v.ursell < 45
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        v = wt.check_validity(0.114, 1.26, 0.358)  # WC1: within second-order theory
    assert not v.warnings
    assert any("steepness" in m for m in wt.check_validity(0.3, 1.0, 1.0, warn=False).warnings)
    assert any("depth" in m for m in wt.check_validity(0.3, 5.0, 0.35, warn=False).warnings)


def test_jonswap_spectrum_and_components():
    hs, tp = 0.12, 1.6
    f = np.linspace(0.01, 10, 200001)
    s = wt.jonswap_spectrum(f, hs, tp)
    assert 4 * math.sqrt(np.trapezoid(s, f)) == pytest.approx(hs, rel=1e-3)
    assert f[np.argmax(s)] == pytest.approx(1 / tp, rel=1e-3)
    a, w, ph = wt.jonswap_components(hs, tp, 3.3, 128, seed=7)
    a2, w2, ph2 = wt.jonswap_components(hs, tp, 3.3, 128, seed=7)
    assert np.array_equal(ph, ph2) and not np.array_equal(ph, wt.jonswap_components(hs, tp, 3.3, 128, seed=8)[2])
    # The components carry (almost) all the variance: band 0.5..2.5 fp.
    assert 4 * math.sqrt(np.sum(a**2) / 2) == pytest.approx(hs, rel=0.02)
    # A synthetic record of these components gives back Hs and Tp through the periodogram.
    T_rec = 2 * math.pi / (w[1] - w[0])  # one repeat period: the periodogram resolves every component
    t = np.arange(0, T_rec, 0.02)
    eta = np.sum(a[:, None] * np.cos(w[:, None] * t[None, :] + ph[:, None]), axis=0)
    from solver.flume.analysis import spectral_height

    hm0, tpeak = spectral_height(t, eta)
    assert hm0 == pytest.approx(4 * math.sqrt(np.sum(a**2) / 2), rel=1e-3)
    assert tpeak == pytest.approx(tp, rel=0.05)


def test_stokes_wavelength_deep_water_limit():
    # Deep water, no current: omega^2 = g k (1 + (ka)^2) (Stokes), so at a fixed period L = L0 (1 + (ka)^2).
    T, d, H = 1.0, 50.0, 0.02
    L0 = float(wt.wavelength(T, d))
    ka = 2 * np.pi / L0 * H / 2
    L = wt.stokes_wavelength(H, T, d, closed_flume=False)
    assert L / L0 - 1 == pytest.approx(ka**2, rel=0.02)
    assert wt.stokes_wavelength(H, T, d) < L  # the return current of a closed flume shortens it
    assert wt.stokes_wavelength(1e-6, 1.8, 0.448) == pytest.approx(float(wt.wavelength(1.8, 0.448)), rel=1e-9)
