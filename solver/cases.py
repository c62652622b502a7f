"""Diagnostics of each validation case: what is sampled over time and what goes into the summary."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from . import wave_theory as wt

DATA_DIR = Path(__file__).parent / "data"


class CaseState:
    """What a case has accumulated, as plain JSON for checkpoints: the attributes named in ``persistent``."""

    persistent: tuple[str, ...] = ()

    def state_dict(self) -> dict:
        def plain(v):
            if isinstance(v, np.ndarray):
                return {"__array__": v.tolist()}
            if isinstance(v, list):
                return [plain(x) for x in v]
            return v

        return {k: plain(getattr(self, k)) for k in self.persistent}

    def load_state_dict(self, d: dict) -> None:
        def back(v):
            if isinstance(v, dict) and "__array__" in v:
                return np.array(v["__array__"])
            if isinstance(v, list):
                return [back(x) for x in v]
            return v

        for k in self.persistent:
            setattr(self, k, back(d[k]))


def martin_moyce_n2() -> np.ndarray:
    """Martin & Moyce (1952) surge front, n^2 = 2: columns T = t sqrt(2g/a), Z = x_front / a."""
    lines = (DATA_DIR / "martin_moyce_1952_n2.csv").read_text().splitlines()
    rows = [ln.split(",") for ln in lines if ln.strip() and not ln.startswith("#") and not ln.startswith("T")]
    return np.array(rows, dtype=float)


class Hydrostatic(CaseState):
    """Still water: pressure against rho0 g (d - z) below 3 dp, particle displacement after settling."""

    persistent = ("ref_pos", "max_disp_dp", "last")

    def __init__(self, model):
        cfg, layout = model.config, model.layout
        self.cfg = cfg
        self.depth = layout.water_depth_m
        self.dp = cfg.sph.dp
        self.settle_s = cfg.settling.duration_s
        self.ref_pos = None
        self.max_disp_dp = 0.0
        self.last = {}

    def extra_sample_times(self) -> list[float]:
        return [self.settle_s] if self.settle_s > 0 else []

    def sample(self, t: float, sim) -> dict:
        parts = sim.particles()
        fluid = parts["kind"] == 0
        pos = parts["pos"][fluid]
        z = pos[:, 1]
        rho0, g = self.cfg.sph.rho0_kg_m3, self.cfg.sph.gravity_m_s2
        deep = z < self.depth - 3 * self.dp
        ref = rho0 * g * self.depth
        err = (parts["pressure"][fluid][deep] - rho0 * g * (self.depth - z[deep])) / ref
        if self.ref_pos is None and t >= self.settle_s - 1e-12:
            self.ref_pos = pos.copy()
        disp = 0.0
        if self.ref_pos is not None:
            disp = float(np.max(np.linalg.norm(pos - self.ref_pos, axis=1))) / self.dp
            self.max_disp_dp = max(self.max_disp_dp, disp)
        speed = np.linalg.norm(parts["vel"][fluid], axis=1)
        self.last = {"t_s": t, "pressure_error_max": float(np.max(np.abs(err))),
                     "pressure_error_rms": float(np.sqrt(np.mean(err**2))), "max_displacement_dp": disp,
                     "max_speed_m_s": float(speed.max()), "fluid_particles": int(fluid.sum())}
        return self.last

    def summary(self) -> dict:
        return {"water_depth_m": self.depth, "settling_s": self.settle_s,
                "pressure_error_max": self.last.get("pressure_error_max"),
                "pressure_error_rms": self.last.get("pressure_error_rms"),
                "max_displacement_after_settling_dp": self.max_disp_dp,
                "max_speed_m_s": self.last.get("max_speed_m_s"),
                "pressure_error_note": "|p - rho0 g (d - z)| / (rho0 g d) for fluid more than 3 dp below the surface, at the last sample"}


class DamBreak(CaseState):
    """Water column of width a against the left wall: surge-front position over time."""

    persistent = ("front",)

    def __init__(self, model):
        cfg, layout = model.config, model.layout
        self.cfg = cfg
        self.a = layout.water_length_m
        self.height = layout.water_depth_m
        self.x0 = cfg.tank.x0_m
        self.front: list[list[float]] = []

    def extra_sample_times(self) -> list[float]:
        return []

    def sample(self, t: float, sim) -> dict:
        parts = sim.particles()
        fluid = (parts["kind"] == 0) & (parts["tank"] == 0)
        x = parts["pos"][fluid, 0] - self.x0
        front = float(np.max(x))
        self.front.append([t, front])
        g = self.cfg.sph.gravity_m_s2
        return {"t_s": t, "front_x_m": front, "T": t * math.sqrt(2 * g / self.a), "Z": front / self.a}

    def summary(self) -> dict:
        out = {"column_width_m": self.a, "column_height_m": self.height, "front_positions": self.front,
               "front_definition": "largest x of a fluid particle centre, from the wall face"}
        if abs(self.height / self.a - 2.0) < 1e-6 and self.front:
            out.update(compare_martin_moyce(np.array(self.front), self.a, self.cfg.sph.gravity_m_s2))
        return out


def compare_martin_moyce(front: np.ndarray, a: float, g: float, t_max: float = 2.6) -> dict:
    """Relative error of Z against Martin & Moyce at their points with T <= t_max (interpolated in time)."""
    ref = martin_moyce_n2()
    ref = ref[ref[:, 0] <= t_max]
    T = front[:, 0] * math.sqrt(2 * g / a)
    Z = front[:, 1] / a
    ok = ref[:, 0] <= T.max()
    ref = ref[ok]
    Zs = np.interp(ref[:, 0], T, Z)
    rel = (Zs - ref[:, 1]) / ref[:, 1]
    return {"martin_moyce": [{"T": float(r[0]), "Z_ref": float(r[1]), "Z_sph": float(z), "rel_error": float(e)}
                             for r, z, e in zip(ref, Zs, rel)],
            "martin_moyce_max_abs_rel_error": float(np.max(np.abs(rel))) if len(rel) else None}


FLAP_FIELDS = ("angle_rad", "omega_rad_s", "torque_n_m", "energy_j", "pto_damping")


class Waves(CaseState):
    """Regular waves in an empty tank: gauges, wave height at the structure, wavelength, reflection.

    Two gauge readings from the same colour-function column: ``surface`` (the highest C = 1/2
    crossing minus the depth, as DualSPHysics' gauges) and ``volume`` (the integral of C over the
    column, i.e. the water volume per unit length, minus its value at rest). They differ where the
    surface layer of particles loosens: ``surface`` then reads a higher mean level.
    """

    persistent = ("t", "eta", "eta_volume", "rest_column", "profile_eta", "profile_volume", "flap_rows")

    def __init__(self, model):
        self.cfg = model.config
        self.scene = model.wave_scene
        self.depth = model.layout.water_depth_m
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
        from .wave_gauges import WaveGauges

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
        from . import wave_analysis as wa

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
        from . import wave_analysis as wa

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
        from . import wave_analysis as wa
        from .flap_power import power_summary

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
        """Linear potential-flow reference (solver.flaps.linear_response) for each flap as if it were alone
        in the target wave, at its damping at the end of the run; None for a submerged flap."""
        from .flaps import linear_response

        sc = self.scene
        refs = [linear_response(self.cfg.flaps, sc.depth_m, sc.height_m, sc.period_s, float(nu)) for nu in dampings]
        if any(r is None for r in refs):
            return None
        return [{k: r[k] for k in ("theta_amplitude_rad", "mean_power_w", "capture_factor", "source")} for r in refs]

    def _irregular_summary(self, t, eta, eta_v, t_arrive) -> dict:
        from .wave_analysis import spectral_height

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


class FreeDecay(CaseState):
    """Kicked flaps in still water: natural period and decay rate against the added-inertia estimate."""

    persistent = ("rows",)

    def __init__(self, model):
        self.cfg = model.config
        self.depth = model.layout.water_depth_m
        self.rows: list[list[float]] = []  # t, then angle and rate of each flap (tank 0)

    def extra_sample_times(self) -> list[float]:
        return []

    def sample(self, t: float, sim) -> dict:
        fs = sim.flap_state()
        self.rows.append([t] + [float(v) for v in fs["angle_rad"][0]] + [float(v) for v in fs["omega_rad_s"][0]])
        row = {"t_s": t}
        for i in range(sim.n_flaps):
            row.update({f"theta_{i}_rad": float(fs["angle_rad"][0, i]), f"omega_{i}_rad_s": float(fs["omega_rad_s"][0, i]),
                        f"torque_{i}_n_m": float(fs["torque_n_m"][0, i]), f"energy_{i}_j": float(fs["energy_j"][0, i])})
        return row

    def summary(self) -> dict:
        from .flaps import free_decay_estimate

        est = free_decay_estimate(self.cfg.flaps, self.depth)
        rows = np.array(self.rows)
        t, theta = rows[:, 0], rows[:, 1]
        out = {"estimate": est, "water_depth_m": self.depth}
        out.update(first_swing(t, theta))
        below = np.nonzero(np.abs(theta) <= abs(theta[0]) / math.e)[0] if theta[0] != 0 else []
        if len(below):  # how fast an overdamped flap creeps back
            out["time_to_one_over_e_s"] = float(t[below[0]])
            if est.get("creep_time_constant_s"):
                out["creep_ratio_to_estimate"] = out["time_to_one_over_e_s"] / est["creep_time_constant_s"]
        if "natural_period_s" in out and est["natural_period_s"] is not None:
            out["period_ratio_to_estimate"] = out["natural_period_s"] / est["natural_period_s"]
        if "natural_period_s" not in out:
            out["note"] = "the angle did not cross zero twice: overdamped, or run longer"
        return out


CASES = {"hydrostatic": Hydrostatic, "dam_break": DamBreak, "waves": Waves, "free_decay": FreeDecay}
