"""The wave-flume case: gauges and flaps sampled in time; wave height, wavelength, reflection, flap power."""

from __future__ import annotations

import numpy as np

from ..flume import wave_theory as wt
from .base import CaseState

FLAP_FIELDS = ("angle_rad", "omega_rad_s", "torque_n_m", "energy_j", "pto_damping")


class Waves(CaseState):
    """Regular waves in an empty tank: gauges, wave height at the structure, wavelength, reflection.

    Two gauge readings from the same colour-function column: ``surface`` (the highest C = 1/2
    crossing minus the depth, as DualSPHysics' gauges) and ``volume`` (the integral of C over the
    column, i.e. the water volume per unit length, minus its value at rest). They differ where the
    surface layer of particles loosens: ``surface`` then reads a higher mean level.
    """

    persistent = ("t", "eta", "eta_volume", "rest_column", "profile_eta", "profile_volume", "flap_rows")

    def __init__(self, scene):
        self.cfg = scene.config
        self.scene = scene.wave
        self.depth = scene.layout.water_depth_m
        self.x0 = self.cfg.tank.x0_m
        self.gauges = [self.x0 + x for x in self.scene.gauges_x_m]
        self.n_main = len(self.gauges)
        # Profile gauges (every L/4) are kept out of the CSV: they feed the height-along-the-tank summary.
        self.gauges += [self.x0 + x for x in self.scene.profile_gauges_x_m]
        self.t: list[float] = []
        self.eta: list[np.ndarray] = []
        self.eta_volume: list[np.ndarray] = []
        self.profile_eta: list[np.ndarray] = []
        self.profile_volume: list[np.ndarray] = []
        self.rest_column = None  # integral of C at each gauge in the still water of t = 0 (m)
        self._gauges = None
        self.flap_rows: list[list[float]] = []  # per sample: angle, rate, torque, energy, damping of each flap

    def extra_sample_times(self) -> list[float]:
        return []

    def sample(self, t: float, sim) -> dict:
        from ..flume.gauges import WaveGauges

        if self._gauges is None:  # first sample (t = 0) fixes the rest column, or a resumed run brings it
            rest = None if self.rest_column is None else np.asarray(self.rest_column)[None, :]
            self._gauges = WaveGauges(sim, self.gauges, rest)
            self.rest_column = self._gauges.rest_column[0].copy()
        read = self._gauges.read()
        surface, volume = read["surface_m"][0], read["volume_m"][0]  # tank 0
        surface, profile_surface = surface[:self.n_main], surface[self.n_main:]
        volume, profile_volume = volume[:self.n_main], volume[self.n_main:]
        self.t.append(t)
        self.eta.append(surface)
        self.eta_volume.append(volume)
        self.profile_eta.append(profile_surface)
        self.profile_volume.append(profile_volume)
        row = {"t_s": t}
        row.update({f"eta_{i}_m": float(e) for i, e in enumerate(surface)})
        row.update({f"eta_volume_{i}_m": float(e) for i, e in enumerate(volume)})
        if sim.n_flaps:
            fs = {k: v[0] for k, v in sim.flap_state().items()}  # tank 0
            self.flap_rows.append([float(v) for k in FLAP_FIELDS for v in fs[k]])
            for i in range(sim.n_flaps):
                row.update({f"theta_{i}_rad": float(fs["angle_rad"][i]), f"omega_{i}_rad_s": float(fs["omega_rad_s"][i]),
                            f"torque_{i}_n_m": float(fs["torque_n_m"][i]),
                            f"power_{i}_w": float(fs["pto_damping"][i] * fs["omega_rad_s"][i] ** 2),
                            f"energy_{i}_j": float(fs["energy_j"][i])})
        return row

    def summary(self) -> dict:
        from ..flume import analysis as wa

        sc = self.scene
        out = {"wave_scene": sc.to_dict(),
               "gauge_method": "surface: highest colour C = 1/2 crossing; volume: integral of C over the column minus its rest value"}
        t = np.array(self.t)
        eta = np.array(self.eta)
        eta_v = np.array(self.eta_volume)
        T = sc.period_s
        t_arrive = sc.ramp_s + sc.structure_x_m / sc.group_velocity_m_s + 2 * T
        if self.cfg.waves.kind == "jonswap":
            return {**out, **self._irregular_summary(t, eta, eta_v, t_arrive)}
        if self.flap_rows:
            out.update(self._flap_summary(t))
        window = wa.whole_periods_window(t, T, t_arrive, t[-1] + 1e-9)
        n_periods = int(round((t[window][-1] - t[window][0]) / T)) if window.sum() > 1 else 0
        out["analysis_window_s"] = [float(t[window][0]), float(t[window][-1])] if n_periods else None
        out["analysis_periods"] = n_periods
        if n_periods < 2 or np.isnan(eta[window]).any():
            out["analysis_note"] = "run too short (or a gauge ran dry) for a steady window of 2 whole periods"
            return out
        tw = t[window]
        sg = sc.structure_gauge
        fits = [wa.harmonic_fit(tw, eta[window, g], T) for g in range(eta.shape[1])]
        amps1 = np.array([f[1][0] for f in fits])
        fit_v = wa.harmonic_fit(tw, eta_v[window, sg], T)
        h_struct = 2 * abs(amps1[sg])
        heights, _ = wa.zero_up_crossing(tw, eta[window, sg])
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
            k_meas = wa.wavenumber_from_phase(xs, amps1[refl])
            r = wa.reflection(xs, amps1[refl], k_meas)
            out.update({"wavelength_m": float(2 * np.pi / k_meas), "wavelength_linear_m": sc.wavelength_m,
                        "wavelength_error": float(k_lin / k_meas - 1), "reflection": r,
                        "reflection_coefficient": r["reflection_coefficient"]})
        prof = out["profile"] = self._profile(t)
        L_stokes = wt.stokes_wavelength(sc.height_m, T, sc.depth_m, self.cfg.sph.gravity_m_s2)
        L_open = wt.stokes_wavelength(sc.height_m, T, sc.depth_m, self.cfg.sph.gravity_m_s2, closed_flume=False)
        out["wavelength_stokes_m"] = {"closed_flume": L_stokes, "no_return_current": L_open}
        if "wavelength_m" in prof:
            out["wavelength_profile_m"] = prof["wavelength_m"]
            out["wavelength_profile_error"] = prof["wavelength_m"] / sc.wavelength_m - 1
        return out

    def _profile(self, t) -> dict:
        """First- and second-harmonic heights along the tank, each gauge from its own arrival + 2 T.

        A free second harmonic (first-order generation) beats with the bound one, so the 2 omega
        height oscillates along the tank; with second-order generation it stays near the Stokes value.
        """
        from ..flume import analysis as wa

        sc = self.scene
        T = sc.period_s
        eta, vol = np.array(self.profile_eta), np.array(self.profile_volume)
        rows = {"x_m": [], "height_m": [], "height_volume_m": [], "second_harmonic_height_m": []}
        first = []
        for i, x in enumerate(sc.profile_gauges_x_m):
            w = wa.whole_periods_window(t, T, sc.ramp_s + x / sc.group_velocity_m_s + 2 * T, t[-1] + 1e-9)
            if w.sum() < 2 or (t[w][-1] - t[w][0]) < 2 * T - 1e-6 or np.isnan(eta[w, i]).any():
                continue
            fit, fit_v = wa.harmonic_fit(t[w], eta[w, i], T), wa.harmonic_fit(t[w], vol[w, i], T)
            rows["x_m"].append(float(x))
            rows["height_m"].append(float(2 * abs(fit[1][0])))
            rows["height_volume_m"].append(float(2 * abs(fit_v[1][0])))
            rows["second_harmonic_height_m"].append(float(2 * abs(fit[1][1])))
            first.append(fit[1][0])
        k, d, H = 2 * np.pi / sc.wavelength_m, sc.depth_m, sc.height_m
        rows["stokes_second_harmonic_height_m"] = float(
            2 * k * H**2 / 16 * np.cosh(k * d) * (2 + np.cosh(2 * k * d)) / np.sinh(k * d) ** 3)
        # Wavelength from the phase slope over every profile gauge from L/2 on (local modes have decayed).
        far = [i for i, x in enumerate(rows["x_m"]) if x >= 0.5 * sc.wavelength_m - 1e-9]
        if len(far) >= 2:
            k_meas = wa.wavenumber_from_phase(np.array(rows["x_m"])[far], np.array(first)[far])
            rows["wavelength_m"] = float(2 * np.pi / k_meas)
        return rows


    def _flap_summary(self, t) -> dict:
        """Power and capture factor over the last whole periods (at most 5) of the run."""
        from ..flume import analysis as wa
        from ..bodies.flap_power import power_summary

        sc, T = self.scene, self.scene.period_s
        rows = np.array(self.flap_rows)
        nf = rows.shape[1] // len(FLAP_FIELDS)
        col = {k: rows[:, j * nf:(j + 1) * nf] for j, k in enumerate(FLAP_FIELDS)}
        # Last 5 whole periods, none of them before the waves reach the last flap (+ 2 T to settle).
        steady = sc.ramp_s + max(sc.flaps_x_m) / sc.group_velocity_m_s + 2 * T
        out = power_summary(t, col["angle_rad"], col["energy_j"], col["pto_damping"], T,
                            min(steady, t[-1] - 2 * T))
        if out["power_periods"] == 0:
            return out
        out["power_window_steady"] = bool(out["power_window_s"][0] >= steady - 1e-9)  # False: a short run
        mean_power = np.array(out["mean_power_w"])
        flux = sc.energy_flux_w_m  # E_i C_g with the target height, B = 1 m
        out.update({"capture_factor": float(mean_power.sum() / flux),
                    "capture_factor_per_flap": [float(v / flux) for v in mean_power],
                    "incident_energy_flux_w_m": flux})
        refl = sc.reflection_gauges
        if len(refl) >= 2 and self.t:
            eta = np.array(self.eta)
            w = wa.whole_periods_window(t, T, sc.ramp_s + sc.gauges_x_m[refl[0]] / sc.group_velocity_m_s + 2 * T, t[-1] + 1e-9)
            if w.sum() > 2 and (t[w][-1] - t[w][0]) >= 2 * T - 1e-6:
                xs = np.array(sc.gauges_x_m)[refl]
                amps1 = np.array([wa.harmonic_fit(t[w], eta[w, g], T)[1][0] for g in refl])
                r = wa.reflection(xs, amps1, 2 * np.pi / sc.wavelength_m)
                h_inc = 2 * r["incident_amplitude_m"]
                flux_meas = float(wt.energy_flux(h_inc, T, sc.depth_m, self.cfg.sph.rho0_kg_m3, self.cfg.sph.gravity_m_s2))
                out.update({"incident_height_measured_m": h_inc, "reflection_coefficient_flaps": r["reflection_coefficient"],
                            "capture_factor_measured_height": float(mean_power.sum() / flux_meas)})
        out["linear_theory_isolated_flap"] = self._linear_theory(col["pto_damping"][-1])
        return out

    def _linear_theory(self, dampings) -> list | None:
        """Linear potential-flow reference (solver.bodies.flap_theory.linear_response) for each flap as if it were alone
        in the target wave, at its damping at the end of the run; None for a submerged flap."""
        from ..bodies.flap_theory import linear_response

        sc = self.scene
        refs = [linear_response(self.cfg.flaps, sc.depth_m, sc.height_m, sc.period_s, float(nu)) for nu in dampings]
        if any(r is None for r in refs):
            return None
        return [{k: r[k] for k in ("theta_amplitude_rad", "mean_power_w", "capture_factor", "source")} for r in refs]

    def _irregular_summary(self, t, eta, eta_v, t_arrive) -> dict:
        from ..flume.analysis import spectral_height

        sc = self.scene
        window = t >= t_arrive
        out = {"analysis_window_s": [float(t[window][0]), float(t[-1])] if window.sum() > 1 else None}
        if window.sum() < 16 or (t[-1] - t_arrive) < 10 * sc.period_s:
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
