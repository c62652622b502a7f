"""Analysis of wave-gauge records (numpy): harmonic fit, zero crossings, wavelength, reflection, arrival time,
spectral height (Hm0, Tp), and the summaries of a wave scene's records (regular, irregular, height profile).

Convention: a record eta(t) is fitted as a0 + Re(sum_n A_n exp(i n omega t)); an incident wave
Re(a_I exp(i(omega t - k x))) has the complex amplitude a_I exp(-i k x) at gauge x.
"""

from __future__ import annotations

import math

import numpy as np

# Whole periods after the wave's arrival a record needs before it is analysed: a regular wave's height
# (harmonic fit over at least 2 periods), a JONSWAP sea's Hm0 and Tp (a periodogram over 10 peak periods).
MIN_PERIODS_REGULAR = 2
MIN_PERIODS_JONSWAP = 10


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


def incident_decay(x_m, amplitudes, k: float, wavelength_m: float) -> dict:
    """Loss per wavelength of the incident wave, separated from a reflected one: least squares of
    A_m = a_I exp(-mu x_m) exp(-i k x_m) + a_R exp(i k x_m) over mu (a scan, then a parabola through the
    best three), a_I and a_R linear at each mu. Returns the loss 1 - exp(-mu L) and the reflection."""
    x = np.asarray(x_m, float) - float(np.min(x_m))
    A = np.asarray(amplitudes, complex)

    def residual(mu):
        M = np.column_stack([np.exp(-(mu + 1j * k) * x), np.exp(1j * k * x)])
        coef, *_ = np.linalg.lstsq(M, A, rcond=None)
        return float(np.sum(np.abs(M @ coef - A) ** 2)), coef

    # Losses from -30 % to +60 % per wavelength.
    mus = np.linspace(-math.log(1.3), -math.log(0.4), 451) / wavelength_m
    res = np.array([residual(m)[0] for m in mus])
    i = int(np.clip(np.argmin(res), 1, len(mus) - 2))
    r0, r1, r2 = res[i - 1:i + 2]
    denom = r0 - 2 * r1 + r2
    mu = mus[i] + (0.5 * (r0 - r2) / denom * (mus[1] - mus[0]) if denom > 0 else 0.0)
    _, (a_i, a_r) = residual(mu)
    return {"loss_per_wavelength": float(1 - math.exp(-mu * wavelength_m)),
            "reflection_coefficient": float(abs(a_r) / abs(a_i)) if abs(a_i) > 0 else float("nan")}


def spectral_height(t_s, eta_m) -> tuple[float, float]:
    """Hm0 = 4 sqrt(m0) (m) and peak period Tp (s) of a record, from its periodogram."""
    t = np.asarray(t_s, float)
    eta = np.asarray(eta_m, float) - np.mean(eta_m)
    dt = t[1] - t[0]
    spec = np.abs(np.fft.rfft(eta)) ** 2 * 2 * dt / len(eta)
    f = np.fft.rfftfreq(len(eta), dt)
    m0 = np.sum(spec[1:]) * (f[1] - f[0])
    return 4 * math.sqrt(m0), 1.0 / f[1 + np.argmax(spec[1:])]


# ---------------------------------------------------------------- records of a wave scene
# ``scene``: a solver.flume.wave_scene.WaveScene (period, ramp, group velocity, gauges, target height).

def arrival_time_s(scene, x_m: float, settle_periods: int = 2) -> float:
    """When the generated wave has reached x (m from the paddle) and settled: ramp + x / c_g + 2 T (s)."""
    return scene.ramp_s + x_m / scene.group_velocity_m_s + settle_periods * scene.period_s


def incident_reflected(t, eta, scene, wavenumber: float, gauges=None) -> dict | None:
    """Incident and reflected first-harmonic amplitudes (``reflection``) over the whole periods from the
    wave's arrival at the first of ``gauges`` (default: the scene's reflection array); None where fewer
    than 2 gauges or 2 periods."""
    refl = scene.reflection_gauges if gauges is None else gauges
    T = scene.period_s
    if len(refl) < 2:
        return None
    w = whole_periods_window(t, T, arrival_time_s(scene, scene.gauges_x_m[refl[0]]), t[-1] + 1e-9)
    if not (w.sum() > 2 and (t[w][-1] - t[w][0]) >= 2 * T - 1e-6):
        return None
    xs = np.array(scene.gauges_x_m)[refl]
    amps1 = np.array([harmonic_fit(t[w], eta[w, g], T)[1][0] for g in refl])
    return reflection(xs, amps1, wavenumber)


def height_profile(t, eta, vol, scene) -> dict:
    """First- and second-harmonic heights along the tank at the scene's profile gauges (columns of eta,
    vol), each gauge from its own arrival + 2 T.

    A free second harmonic (first-order generation) beats with the bound one, so the 2 omega
    height oscillates along the tank; with second-order generation it stays near the Stokes value.
    """
    sc = scene
    T = sc.period_s
    rows = {"x_m": [], "height_m": [], "height_volume_m": [], "second_harmonic_height_m": []}
    first, first_v = [], []
    for i, x in enumerate(sc.profile_gauges_x_m):
        w = whole_periods_window(t, T, arrival_time_s(sc, x), t[-1] + 1e-9)
        if w.sum() < 2 or (t[w][-1] - t[w][0]) < 2 * T - 1e-6 or np.isnan(eta[w, i]).any():
            continue
        fit, fit_v = harmonic_fit(t[w], eta[w, i], T), harmonic_fit(t[w], vol[w, i], T)
        rows["x_m"].append(float(x))
        rows["height_m"].append(float(2 * abs(fit[1][0])))
        rows["height_volume_m"].append(float(2 * abs(fit_v[1][0])))
        rows["second_harmonic_height_m"].append(float(2 * abs(fit[1][1])))
        first.append(fit[1][0])
        first_v.append(fit_v[1][0])
    k, d, H = 2 * np.pi / sc.wavelength_m, sc.depth_m, sc.height_m
    rows["stokes_second_harmonic_height_m"] = float(
        2 * k * H**2 / 16 * np.cosh(k * d) * (2 + np.cosh(2 * k * d)) / np.sinh(k * d) ** 3)
    # Wavelength from the phase slope over every profile gauge from L/2 on (local modes have decayed).
    far = [i for i, x in enumerate(rows["x_m"]) if x >= 0.5 * sc.wavelength_m - 1e-9]
    if len(far) >= 2:
        k_meas = wavenumber_from_phase(np.array(rows["x_m"])[far], np.array(first)[far])
        rows["wavelength_m"] = float(2 * np.pi / k_meas)
    # Height loss per wavelength of the incident wave over the same gauges, the reflected wave (whose
    # beat with it makes H itself ripple along the tank) separated out (incident_decay).
    if len(far) >= 3:
        xs = np.array(rows["x_m"])[far]
        k_far = 2 * np.pi / rows["wavelength_m"]
        for amps, name in ((np.array(first)[far], "height_loss_per_wavelength"),
                           (np.array(first_v)[far], "height_loss_per_wavelength_volume")):
            rows[name] = incident_decay(xs, amps, k_far, sc.wavelength_m)["loss_per_wavelength"]
        rows["height_loss_span_m"] = [float(xs[0]), float(xs[-1])]
    return rows


def regular_wave_summary(t, eta, eta_v, profile_eta, profile_volume, scene, g: float) -> dict:
    """Height at the structure gauge (harmonic fit and zero crossings, both gauge readings), wavelength and
    reflection from the reflection array, the height profile along the tank, over the whole periods
    from the wave's arrival at the structure to the end of the record."""
    from .wave_theory import stokes_wavelength

    sc = scene
    T = sc.period_s
    out = {}
    window = whole_periods_window(t, T, arrival_time_s(sc, sc.structure_x_m), t[-1] + 1e-9)
    n_periods = int(round((t[window][-1] - t[window][0]) / T)) if window.sum() > 1 else 0
    out["analysis_window_s"] = [float(t[window][0]), float(t[window][-1])] if n_periods else None
    out["analysis_periods"] = n_periods
    if n_periods < MIN_PERIODS_REGULAR or np.isnan(eta[window]).any():
        out["analysis_note"] = "run too short (or a gauge ran dry) for a steady window of 2 whole periods"
        return out
    tw = t[window]
    sg = sc.structure_gauge
    fits = [harmonic_fit(tw, eta[window, gi], T) for gi in range(eta.shape[1])]
    amps1 = np.array([f[1][0] for f in fits])
    fit_v = harmonic_fit(tw, eta_v[window, sg], T)
    h_struct = 2 * abs(amps1[sg])
    heights, _ = zero_up_crossing(tw, eta[window, sg])
    k_lin = 2 * np.pi / sc.wavelength_m
    out.update({
        "wave_height_structure_m": float(h_struct),
        "wave_height_structure_zero_crossing_m": float(np.mean(heights)) if len(heights) else None,
        "wave_height_error": float(h_struct / sc.height_m - 1),
        "wave_height_structure_volume_m": float(2 * abs(fit_v[1][0])),
        "wave_height_error_volume": float(2 * abs(fit_v[1][0]) / sc.height_m - 1),
        "second_harmonic_ratio": float(abs(fits[sg][1][1]) / abs(amps1[sg])),
        "mean_level_structure_m": float(fits[sg][0]),
        "mean_level_structure_volume_m": float(fit_v[0]),
    })
    refl = sc.reflection_gauges
    if len(refl) >= 2:
        xs = np.array(sc.gauges_x_m)[refl]
        k_meas = wavenumber_from_phase(xs, amps1[refl])
        r = reflection(xs, amps1[refl], k_meas)
        out.update({"wavelength_m": float(2 * np.pi / k_meas), "wavelength_linear_m": sc.wavelength_m,
                    "wavelength_error": float(k_lin / k_meas - 1), "reflection": r,
                    "reflection_coefficient": r["reflection_coefficient"]})
    prof = out["profile"] = height_profile(t, profile_eta, profile_volume, sc)
    L_stokes = stokes_wavelength(sc.height_m, T, sc.depth_m, g)
    L_open = stokes_wavelength(sc.height_m, T, sc.depth_m, g, closed_flume=False)
    out["wavelength_stokes_m"] = {"closed_flume": L_stokes, "no_return_current": L_open}
    for key in ("height_loss_per_wavelength", "height_loss_per_wavelength_volume"):
        if key in prof:
            out[key] = prof[key]
    if "wavelength_m" in prof:
        out["wavelength_profile_m"] = prof["wavelength_m"]
        out["wavelength_profile_error"] = prof["wavelength_m"] / sc.wavelength_m - 1
    return out


def irregular_wave_summary(t, eta, eta_v, scene) -> dict:
    """Hm0 and Tp at the structure gauge from the wave's arrival there (a JONSWAP record)."""
    sc = scene
    t_arrive = arrival_time_s(sc, sc.structure_x_m)
    window = t >= t_arrive
    out = {"analysis_window_s": [float(t[window][0]), float(t[-1])] if window.sum() > 1 else None}
    if window.sum() < 16 or (t[-1] - t_arrive) < MIN_PERIODS_JONSWAP * sc.period_s:
        out["analysis_note"] = "a JONSWAP record needs at least 10 peak periods after the waves arrive"
        return out
    sg = sc.structure_gauge
    hm0, tp = spectral_height(t[window], eta[window, sg])
    hm0_v, _ = spectral_height(t[window], eta_v[window, sg])
    out.update({"hm0_structure_m": hm0, "hm0_error": hm0 / sc.height_m - 1, "tp_structure_s": tp,
                "hm0_structure_volume_m": hm0_v, "hm0_error_volume": hm0_v / sc.height_m - 1,
                "analysis_note": "Hm0 = 4 sqrt(m0) of the gauge periodogram; one realisation, so expect "
                                 "sampling scatter of several % on short records"})
    return out
