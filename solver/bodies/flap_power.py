"""Time-averaged PTO power over whole wave periods (numpy): the energy counter and eq. (15).

The mean absorbed power is the rise of the absorbed-energy counter (the sum of nu Omega^2 dt taken
every step) over n whole periods ending at the last sample, n <= ``max_periods`` and none of them
before ``steady_from_s``; the counter is interpolated at the window's start, so the window is whole
periods long whatever the sampling. Eq. (15) of the paper, P = 1/2 omega^2 nu theta_w^2, uses the
first-harmonic amplitude of the angle over the same window; the two agree for a sinusoidal motion.
"""

from __future__ import annotations

import math

import numpy as np

from ..config import GRAVITY_M_S2, RHO0_KG_M3
from ..flume.analysis import harmonic_fit


def period_means(t_s, y, t_start_s: float, period_s: float, n_periods: int) -> list[float]:
    """Mean of y over each of n whole periods from t_start_s, from the signal interpolated at 64 points
    per period, so that any sampling (even sparser than a period) works."""
    k = np.arange(n_periods)[:, None] + (np.arange(64)[None, :] + 0.5) / 64
    return [float(v) for v in np.interp(t_start_s + k * period_s, t_s, y).mean(axis=1)]


def window_mean_power(t_s: np.ndarray, energy_j: np.ndarray, t0_s: float, t1_s: float) -> np.ndarray:
    """Mean power per flap (columns of energy_j) over [t0_s, t1_s]: the counter's rise over the span,
    interpolated at both ends."""
    rise = [np.interp(t1_s, t_s, energy_j[:, f]) - np.interp(t0_s, t_s, energy_j[:, f]) for f in range(energy_j.shape[1])]
    return np.array(rise) / (t1_s - t0_s)


def power_history(t_s, energy_j, period_s: float, steady_from_s: float, block_periods: int = 5) -> list[dict]:
    """Mean power per flap over consecutive blocks of ``block_periods`` whole periods, counted back from
    the last sample, none starting before ``steady_from_s``; oldest block first.

    One window says nothing about whether the flap has settled: at d = 0.448 m the power of the last
    5 periods changes by tens of percent between 20 s and 60 s (docs/flaps.md), and the history shows it.
    """
    t = np.asarray(t_s, float)
    energy = np.atleast_2d(np.asarray(energy_j, float).T).T
    span = block_periods * period_s
    blocks, end = [], t[-1]
    while end - span >= steady_from_s - 1e-9:
        p = window_mean_power(t, energy, end - span, end)
        blocks.append({"window_s": [float(end - span), float(end)], "mean_power_w": [float(v) for v in p],
                       "mean_power_total_w": float(p.sum())})
        end -= span
    return blocks[::-1]


def angle_amplitudes(t_s, angle_rad, t0_s: float, period_s: float, trend: bool = False) -> list[float]:
    """First-harmonic angle amplitude per flap (rad) over the samples from t0_s on; ``trend`` fits a
    straight line beside the harmonics (harmonic_fit), so that a drifting mean does not leak in."""
    t = np.asarray(t_s, float)
    angle = np.atleast_2d(np.asarray(angle_rad, float).T).T
    window = t >= t0_s - 1e-9
    return [float(abs(harmonic_fit(t[window], angle[window, f], period_s, trend=trend)[1][0])) for f in range(angle.shape[1])]


def period_table(t_s, angle_rad, energy_j, period_s: float, end_s: float) -> list[dict]:
    """Per whole wave period, oldest first: mean power per flap (W/m, the counter's rise over the
    period), first-harmonic angle amplitude (fitted beside a straight line, so that a drifting mean
    does not leak into it) and mean angle per flap (rad).

    The periods are aligned to end at ``end_s`` (a run's duration, where its power window ends), start
    at or after t = 0 and end at or before the last sample, so a run still going is read on the same
    periods as a finished one. For comparing resolutions period by period where one window mean hides
    a trend (the window is not a steady state at d = 0.448 m, docs/flaps.md).
    """
    t = np.asarray(t_s, float)
    angle, energy = (np.atleast_2d(np.asarray(a, float).T).T for a in (angle_rad, energy_j))
    first = end_s - math.floor(end_s / period_s + 1e-9) * period_s
    rows, start = [], first
    while start + period_s <= t[-1] + 1e-9:
        end = start + period_s
        inside = (t >= start - 1e-9) & (t < end - 1e-9)  # half-open: the end sample repeats the start's phase
        fits = [harmonic_fit(t[inside], angle[inside, f], period_s, trend=True) for f in range(angle.shape[1])]
        rows.append({"window_s": [float(start), float(end)],
                     "mean_power_w": [float(p) for p in window_mean_power(t, energy, start, end)],
                     "theta_amplitude_rad": [float(abs(a[0])) for _, a in fits],
                     "theta_mean_rad": [float(m) for m, _ in fits]})
        start = end
    return rows


def power_summary(t_s, angle_rad, energy_j, damping, period_s: float, steady_from_s: float,
                  max_periods: int = 5) -> dict:
    """Per flap (columns of the 2D arrays): mean power (W/m), eq. (15) power, angle amplitude, window."""
    t = np.asarray(t_s, float)
    angle, energy, damping = (np.atleast_2d(np.asarray(a, float).T).T for a in (angle_rad, energy_j, damping))
    t_end = t[-1]
    start = max(steady_from_s, t_end - max_periods * period_s)
    n = int(math.floor((t_end - start) / period_s + 1e-9))
    if n < 1:
        return {"power_window_s": None, "power_periods": 0,
                "power_note": "run too short: no whole period after the transient"}
    t0 = t_end - n * period_s
    mean_power = window_mean_power(t, energy, t0, t_end)
    window = t >= t0 - 1e-9
    omega = 2 * math.pi / period_s
    amps = angle_amplitudes(t, angle, t0, period_s)
    amps_detrended = angle_amplitudes(t, angle, t0, period_s, trend=True)  # free of the lean's drift
    # Mean angle per whole period, first and last of the window: a flap pushed over by a mean head
    # difference (water carried over its top and not returned, docs/flaps.md) drifts; its power is
    # then not a steady-state value.
    means = [period_means(t, angle[:, f], t0, period_s, n) for f in range(angle.shape[1])]
    first, last = [m[0] for m in means], [m[-1] for m in means]
    return {"power_window_s": [float(t0), float(t_end)], "power_periods": n,
            "theta_mean_rad": [float(angle[window, f].mean()) for f in range(angle.shape[1])],
            "theta_mean_drift_rad_per_period": [(b - a) / max(n - 1, 1) for a, b in zip(first, last)],
            "power_note": "mean over whole periods from the absorbed-energy counter (sum of nu Omega^2 dt)",
            "mean_power_w": [float(p) for p in mean_power], "mean_power_total_w": float(sum(mean_power)),
            "mean_power_eq15_w": [float(0.5 * omega**2 * damping[-1, f] * a**2) for f, a in enumerate(amps)],
            "theta_amplitude_rad": [float(a) for a in amps],
            "theta_amplitude_detrended_rad": [float(a) for a in amps_detrended],
            "power_history": power_history(t, energy, period_s, steady_from_s, max_periods)}


def power_window_earliest_s(scene, t_end_s: float) -> float:
    """Where the power window may begin: once the waves have reached the last flap and settled
    (solver.flume.analysis.arrival_time_s), or 2 periods before the end in a run too short for that."""
    from ..flume.analysis import arrival_time_s

    return min(arrival_time_s(scene, max(scene.flaps_x_m)), t_end_s - 2 * scene.period_s)


def flap_power_summary(t, angle, energy, damping, scene, eta=None, rho0: float = RHO0_KG_M3,
                       g: float = GRAVITY_M_S2) -> dict:
    """Power and capture factor of the flaps of a wave scene over the last whole periods (at most 5),
    none of them before the waves reach the last flap (+ 2 T to settle); with the gauge records ``eta``
    also the incident height measured by the reflection array and the capture factor on it."""
    from ..flume.analysis import arrival_time_s, incident_reflected
    from ..flume.wave_theory import energy_flux

    sc, T = scene, scene.period_s
    steady = arrival_time_s(sc, max(sc.flaps_x_m))
    out = power_summary(t, angle, energy, damping, T, power_window_earliest_s(sc, t[-1]))
    if out["power_periods"] == 0:
        return out
    out["power_window_steady"] = bool(out["power_window_s"][0] >= steady - 1e-9)  # False: a short run
    mean_power = np.array(out["mean_power_w"])
    flux = sc.energy_flux_w_m  # E_i C_g with the target height, B = 1 m
    out.update({"capture_factor": float(mean_power.sum() / flux),
                "capture_factor_per_flap": [float(v / flux) for v in mean_power],
                "incident_energy_flux_w_m": flux})
    r = incident_reflected(t, eta, sc, 2 * np.pi / sc.wavelength_m) if eta is not None else None
    if r is not None:
        h_inc = 2 * r["incident_amplitude_m"]
        flux_meas = float(energy_flux(h_inc, T, sc.depth_m, rho0, g))
        out.update({"incident_height_measured_m": h_inc, "reflection_coefficient_flaps": r["reflection_coefficient"],
                    "capture_factor_measured_height": float(mean_power.sum() / flux_meas)})
    return out


def first_swing(t: np.ndarray, theta: np.ndarray) -> dict:
    """Natural period and decay from the first swing of a released flap (before reflections return).

    Period: twice the time between the first two zero crossings. Log decrement per cycle: twice
    ln(|first extreme| / |second extreme|), the extremes being the release angle (or the first
    peak) and the peak of the opposite sign after the first crossing; damping ratio from it.
    """
    sign = np.sign(theta)
    cross_idx = np.nonzero(sign[:-1] * sign[1:] < 0)[0]
    out: dict = {}
    if len(cross_idx) < 2:
        return out
    tc = [float(t[i] + theta[i] / (theta[i] - theta[i + 1]) * (t[i + 1] - t[i])) for i in cross_idx[:2]]
    a0 = float(np.max(np.abs(theta[:cross_idx[0] + 1])))
    a1 = float(np.max(np.abs(theta[cross_idx[0] + 1:cross_idx[1] + 1])))
    delta = 2 * math.log(a0 / a1)
    out.update({"natural_period_s": 2 * (tc[1] - tc[0]), "zero_crossings_s": tc, "first_extremes_rad": [a0, a1],
                "log_decrement": delta, "damping_ratio": delta / math.sqrt(4 * math.pi**2 + delta**2),
                "analysis": "first swing: period = 2 x (second - first zero crossing); decrement from the first two extremes"})
    return out
