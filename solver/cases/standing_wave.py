"""The closed-tank standing wave: period and decay against linear theory and the scheme's viscosity.

Started from the linear mode's velocity field (solver.flume.wave_theory.standing_wave) with a flat
surface, the tank holds eta = a cos(k x) sin(omega t). Two gauges at L/4 and 3L/4 (volume reading,
solver.flume.gauges) see it in opposite phase; their half difference, a cos(pi/4) sin(omega t) for
mode 1, cancels what both share (the mean level's drift). From it:

* the period: the mean spacing of its zero crossings (both directions, linear interpolation),
  against 2 pi / omega with omega^2 = g k tanh(k d);
* the decay: the straight-line fit of log |peak| of each half period against the peak times, as the
  loss per period 1 - exp(-gamma T), against the estimate of the artificial viscosity alone,
  nu = alpha h c0 / 8 and gamma = 2 nu k^2 (Lamb's viscous decay of a wave with the scheme's nu).
"""

from __future__ import annotations

import math

import numpy as np

from ..core.constants import smoothing_length, sound_speed_m_s
from ..flume.gauges import WaveGauges
from ..flume.wave_theory import standing_wave
from .base import CaseState


def crossings(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Times where y changes sign (linear interpolation between samples)."""
    s = np.sign(y)
    i = np.nonzero(s[:-1] * s[1:] < 0)[0]
    return t[i] - y[i] * (t[i + 1] - t[i]) / (y[i + 1] - y[i])


def period_and_decay(t: np.ndarray, y: np.ndarray) -> dict:
    """Period (s) from the zero crossings and decay rate gamma (1/s) from the half-period peaks of y."""
    zc = crossings(t, y)
    if len(zc) < 3:
        return {"note": "fewer than 3 zero crossings: run longer"}
    period = 2 * float(np.mean(np.diff(zc)))
    peaks_t, peaks = [], []
    for a, b in zip(zc[:-1], zc[1:]):
        sel = (t > a) & (t < b)
        if sel.any():
            k = np.argmax(np.abs(y[sel]))
            peaks_t.append(t[sel][k])
            peaks.append(abs(y[sel][k]))
    out = {"period_s": period, "crossings": len(zc), "peak_times_s": peaks_t, "peaks_m": peaks}
    if len(peaks) >= 2:
        slope = np.polyfit(peaks_t, np.log(peaks), 1)[0]
        out["decay_rate_per_s"] = float(-slope)
    return out


class StandingWave(CaseState):
    persistent = ("rows",)

    def __init__(self, scene):
        cfg, lay = scene.config, scene.layout
        self.cfg = cfg
        self.length = lay.water_length_m
        self.depth = lay.water_depth_m
        sw = cfg.standing_wave
        self.theory = standing_wave(self.length, self.depth, sw.mode, sw.amplitude_m, cfg.sph.gravity_m_s2)
        self.x0 = cfg.tank.x0_m
        self.gauges_x = [self.x0 + self.length / 4, self.x0 + 3 * self.length / 4]
        self.gauges = None
        self.rows: list[list[float]] = []  # t, eta(L/4), eta(3L/4), volume readings

    def extra_sample_times(self) -> list[float]:
        return []

    def sample(self, t: float, sim) -> dict:
        if self.gauges is None:  # the rest column of a flat surface at t = 0 (or at a resume: the layout's)
            self.gauges = WaveGauges(sim, self.gauges_x)
        r = self.gauges.read()["volume_m"][0]
        self.rows.append([t, float(r[0]), float(r[1])])
        return {"t_s": t, "eta_quarter_m": float(r[0]), "eta_three_quarter_m": float(r[1])}

    def summary(self) -> dict:
        p, sw = self.cfg.sph, self.cfg.standing_wave
        rows = np.array(self.rows)
        t, signal = rows[:, 0], 0.5 * (rows[:, 1] - rows[:, 2])
        k, period = self.theory["wavenumber_rad_m"], self.theory["period_s"]
        h = smoothing_length(p.dp, p.coef_h)
        c0 = sound_speed_m_s(p.coef_sound, p.gravity_m_s2, self.cfg.tank.water_depth_m)
        nu = p.alpha_visc * h * c0 / 8
        gamma_visc = 2 * nu * k * k
        out = {"tank_length_m": self.length, "water_depth_m": self.depth, "mode": sw.mode, "amplitude_m": sw.amplitude_m,
               "kd": k * self.depth, "ka": k * sw.amplitude_m, "depth_over_dp": self.depth / p.dp,
               "period_theory_s": period, "viscosity_estimate_m2_s": nu,
               "decay_per_period_viscous_estimate": 1 - math.exp(-gamma_visc * period),
               "gauges_x_m": self.gauges_x,
               "signal": "half the difference of the volume readings at L/4 and 3L/4"}
        fit = period_and_decay(t, signal)
        out.update({k_: v for k_, v in fit.items() if k_ not in ("peak_times_s", "peaks_m")})
        if "period_s" in fit:
            out["period_error"] = fit["period_s"] / period - 1
        if "decay_rate_per_s" in fit:
            out["decay_per_period"] = 1 - math.exp(-fit["decay_rate_per_s"] * period)
        if fit.get("peaks_m"):
            expected = sw.amplitude_m * abs(math.cos(k * self.length / 4))
            out["first_peak_over_linear"] = fit["peaks_m"][0] / expected
        return out
