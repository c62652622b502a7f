"""Analysis of wave-gauge records (numpy): harmonic fit, zero crossings, wavelength, reflection,
spectral height (Hm0, Tp).

Convention: a record eta(t) is fitted as a0 + Re(sum_n A_n exp(i n omega t)); an incident wave
Re(a_I exp(i(omega t - k x))) has the complex amplitude a_I exp(-i k x) at gauge x.
"""

from __future__ import annotations

import math

import numpy as np


def harmonic_fit(t_s, eta_m, period_s: float, n_harmonics: int = 3, trend: bool = False) -> tuple[float, np.ndarray]:
    """Least-squares fit at the known frequency: returns (mean level, complex amplitudes A_1..A_n).

    ``trend`` adds a straight line to the fit. A signal whose mean drifts by s per period otherwise
    puts about s/pi into A_1 (a ramp's projection on the sine, whatever the number of periods), which
    for a flap leaning 0.045 rad per period is 3 % of its amplitude (benchmarks/RESULTS.md, session 13).
    """
    t = np.asarray(t_s, float)
    eta = np.asarray(eta_m, float)
    w = 2 * math.pi / period_s
    cols = [np.ones_like(t)] + ([t - t.mean()] if trend else [])
    for n in range(1, n_harmonics + 1):
        cols += [np.cos(n * w * t), np.sin(n * w * t)]
    coef, *_ = np.linalg.lstsq(np.column_stack(cols), eta, rcond=None)
    k = 2 if trend else 1  # first harmonic's column
    # a cos + b sin = Re((a - i b) e^{i w t})
    amps = np.array([coef[k + 2 * n] - 1j * coef[k + 2 * n + 1] for n in range(n_harmonics)])
    return float(coef[0]), amps


def zero_up_crossing(t_s, eta_m) -> tuple[np.ndarray, np.ndarray]:
    """Heights (crest - trough, m) and periods (s) of each whole wave between zero up-crossings."""
    t = np.asarray(t_s, float)
    eta = np.asarray(eta_m, float) - np.mean(eta_m)
    idx = np.nonzero((eta[:-1] < 0) & (eta[1:] >= 0))[0]
    tc = t[idx] - eta[idx] * (t[idx + 1] - t[idx]) / (eta[idx + 1] - eta[idx])
    heights = np.array([eta[a:b + 1].max() - eta[a:b + 1].min() for a, b in zip(idx[:-1], idx[1:])])
    return heights, np.diff(tc)


def whole_periods_window(t_s, period_s: float, t_start: float, t_end: float) -> np.ndarray:
    """Mask of samples in the longest span of whole periods inside [t_start, t_end]."""
    t = np.asarray(t_s, float)
    n = int(math.floor((t_end - t_start) / period_s + 1e-9))
    if n < 1:
        return np.zeros_like(t, bool)
    start = t_end - n * period_s
    return (t >= start - 1e-9) & (t < t_end - 1e-9)


def wavenumber_from_phase(x_m, amplitudes) -> float:
    """k (rad/m) from the slope of the first-harmonic phase along the gauges (incident-dominated field)."""
    x = np.asarray(x_m, float)
    order = np.argsort(x)
    phase = np.unwrap(np.angle(np.asarray(amplitudes)[order]))
    slope = np.polyfit(x[order], phase, 1)[0]
    return -slope


def reflection(x_m, amplitudes, k: float) -> dict:
    """Incident and reflected amplitudes by least squares over >= 2 gauges (Goda & Suzuki 1976 for two,
    Mansard & Funke 1980 for three or more): A_m = a_I exp(-i k x_m) + a_R exp(i k x_m)."""
    x = np.asarray(x_m, float)
    A = np.asarray(amplitudes, complex)
    if len(x) < 2:
        raise ValueError("reflection needs at least two gauges")
    M = np.column_stack([np.exp(-1j * k * x), np.exp(1j * k * x)])
    cond = np.linalg.cond(M)
    (a_i, a_r), *_ = np.linalg.lstsq(M, A, rcond=None)
    return {"incident_amplitude_m": float(abs(a_i)), "reflected_amplitude_m": float(abs(a_r)),
            "reflection_coefficient": float(abs(a_r) / abs(a_i)) if abs(a_i) > 0 else float("nan"),
            "condition_number": float(cond)}


def spectral_height(t_s, eta_m) -> tuple[float, float]:
    """Hm0 = 4 sqrt(m0) (m) and peak period Tp (s) of a record, from its periodogram."""
    t = np.asarray(t_s, float)
    eta = np.asarray(eta_m, float) - np.mean(eta_m)
    dt = t[1] - t[0]
    spec = np.abs(np.fft.rfft(eta)) ** 2 * 2 * dt / len(eta)
    f = np.fft.rfftfreq(len(eta), dt)
    m0 = np.sum(spec[1:]) * (f[1] - f[0])
    return 4 * math.sqrt(m0), 1.0 / f[1 + np.argmax(spec[1:])]
