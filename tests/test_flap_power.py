"""Mean PTO power over whole periods: energy counter against eq. (15) on exact sinusoids."""

import math

import numpy as np
import pytest

from solver.bodies.flap_power import period_table, power_summary


def sinusoid(nu, amp, period, t):
    w = 2 * math.pi / period
    theta = amp * np.sin(w * t + 0.3)
    # energy = integral of nu Omega^2 = nu A^2 w^2 (t/2 + sin(2(w t + phi))/(4 w)) - its value at 0
    e = nu * amp**2 * w**2 * (t / 2 + np.sin(2 * (w * t + 0.3)) / (4 * w))
    return theta, e - e[0]


def test_counter_and_eq15_agree_for_a_sinusoid():
    T, nu = 1.8, 20.0
    t = np.arange(0, 20.0 + 1e-9, 0.0713)  # sampling that does not divide the period
    th1, e1 = sinusoid(nu, 0.2, T, t)
    th2, e2 = sinusoid(2 * nu, 0.1, T, t)
    s = power_summary(t, np.column_stack([th1, th2]), np.column_stack([e1, e2]),
                      np.column_stack([np.full_like(t, nu), np.full_like(t, 2 * nu)]), T, steady_from_s=5.0)
    exact = [0.5 * nu * 0.2**2 * (2 * math.pi / T) ** 2, 0.5 * 2 * nu * 0.1**2 * (2 * math.pi / T) ** 2]
    assert s["power_periods"] == 5
    assert s["power_window_s"][1] - s["power_window_s"][0] == pytest.approx(5 * T)
    assert s["mean_power_w"] == pytest.approx(exact, rel=2e-3)
    assert s["mean_power_eq15_w"] == pytest.approx(exact, rel=2e-3)
    assert s["theta_amplitude_rad"] == pytest.approx([0.2, 0.1], rel=1e-3)
    assert s["mean_power_total_w"] == pytest.approx(sum(exact), rel=2e-3)


def test_window_respects_the_transient():
    T = 2.0
    t = np.linspace(0, 9.0, 901)
    th, e = sinusoid(10.0, 0.1, T, t)
    s = power_summary(t, th, e, np.full_like(t, 10.0), T, steady_from_s=4.5)
    assert s["power_periods"] == 2 and s["power_window_s"][0] >= 4.5
    none = power_summary(t, th, e, np.full_like(t, 10.0), T, steady_from_s=8.0)
    assert none["power_periods"] == 0 and none["power_window_s"] is None


def test_mean_angle_and_its_drift():
    # A sinusoid about a mean that falls linearly by 0.01 rad per period: the drift is that slope.
    T, nu = 1.8, 20.0
    t = np.arange(0, 20.0 + 1e-9, 0.009)
    th, e = sinusoid(nu, 0.2, T, t)
    steady = power_summary(t, th, e, np.full_like(t, nu), T, steady_from_s=5.0)
    assert abs(steady["theta_mean_rad"][0]) < 1e-3 and abs(steady["theta_mean_drift_rad_per_period"][0]) < 1e-4
    tilted = power_summary(t, th - 0.01 * t / T, e, np.full_like(t, nu), T, steady_from_s=5.0)
    assert tilted["theta_mean_drift_rad_per_period"][0] == pytest.approx(-0.01, rel=1e-2)
    # The drift leaks about 0.01/pi into the plain fit's amplitude; the detrended fit is free of it.
    assert abs(tilted["theta_amplitude_rad"][0] - 0.2) > 1e-3
    assert tilted["theta_amplitude_detrended_rad"][0] == pytest.approx(0.2, rel=1e-3)
    assert steady["theta_amplitude_detrended_rad"][0] == pytest.approx(steady["theta_amplitude_rad"][0], rel=1e-3)
    assert tilted["theta_mean_rad"][0] == pytest.approx(-0.01 * np.mean(t[t >= tilted["power_window_s"][0] - 1e-9]) / T, rel=1e-2)


def test_power_history_shows_a_changing_power():
    # The amplitude halves at t = 11 s: the history's blocks give the power before and after, the last
    # block equals the summary's window, and no block starts before the transient.
    T, nu = 2.0, 10.0
    t = np.arange(0, 21.0 + 1e-9, 0.01)
    th_a, e_a = sinusoid(nu, 0.2, T, t)
    th_b, e_b = sinusoid(nu, 0.1, T, t)
    late = t >= 11.0
    e = np.where(late, e_a[np.searchsorted(t, 11.0)] + e_b - e_b[np.searchsorted(t, 11.0)], e_a)
    th = np.where(late, th_b, th_a)
    s = power_summary(t, th, e, np.full_like(t, nu), T, steady_from_s=1.0)
    hist = s["power_history"]
    w2 = (2 * math.pi / T) ** 2
    assert [b["window_s"] for b in hist] == [pytest.approx([1.0, 11.0]), pytest.approx([11.0, 21.0])]
    assert hist[0]["mean_power_total_w"] == pytest.approx(0.5 * nu * 0.2**2 * w2, rel=2e-3)
    assert hist[1]["mean_power_total_w"] == pytest.approx(0.5 * nu * 0.1**2 * w2, rel=2e-3)
    assert hist[-1]["mean_power_w"] == pytest.approx(s["mean_power_w"], rel=1e-9)
    assert power_summary(t, th, e, np.full_like(t, nu), T, steady_from_s=1.5)["power_history"][0]["window_s"][0] >= 1.5


def test_period_table_reads_each_period_and_a_run_still_going():
    # Amplitude 0.2 rad, halved at t = 11 s, with a mean falling 0.01 rad per period: each whole
    # period gives its own power, amplitude and mean; the periods end at end_s however far the run got.
    T, nu, w2 = 2.0, 10.0, (2 * math.pi / 2.0) ** 2
    t = np.arange(0, 21.0 + 1e-9, 0.01)
    th_a, e_a = sinusoid(nu, 0.2, T, t)
    th_b, e_b = sinusoid(nu, 0.1, T, t)
    i11 = np.searchsorted(t, 11.0)
    e = np.where(t >= 11.0, e_a[i11] + e_b - e_b[i11], e_a)
    th = np.where(t >= 11.0, th_b, th_a) - 0.01 * t / T
    rows = period_table(t, th, e, T, end_s=21.0)
    assert [r["window_s"] for r in rows] == [pytest.approx([1.0 + 2 * k, 3.0 + 2 * k]) for k in range(10)]
    early, late = rows[:5], rows[5:]
    assert [r["mean_power_w"][0] for r in early] == pytest.approx([0.5 * nu * 0.2**2 * w2] * 5, rel=2e-3)
    assert [r["mean_power_w"][0] for r in late] == pytest.approx([0.5 * nu * 0.1**2 * w2] * 5, rel=2e-3)
    assert [r["theta_amplitude_rad"][0] for r in early] == pytest.approx([0.2] * 5, rel=2e-3)
    assert [r["theta_amplitude_rad"][0] for r in late] == pytest.approx([0.1] * 5, rel=2e-3)
    assert np.diff([r["theta_mean_rad"][0] for r in rows]) == pytest.approx(np.full(9, -0.01), rel=1e-2)
    going = period_table(t[t <= 16.5], th[t <= 16.5], e[t <= 16.5], T, end_s=21.0)
    assert [r["window_s"] for r in going] == [r["window_s"] for r in rows[:7]]
    assert [r["mean_power_w"] for r in going] == [r["mean_power_w"] for r in rows[:7]]
