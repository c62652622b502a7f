"""The wave-flume case: gauges and flaps sampled in time; wave height, wavelength, reflection, flap power."""

from __future__ import annotations

import numpy as np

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
        from ..bodies.flap_power import flap_power_summary
        from ..bodies.flap_theory import isolated_flap_reference
        from ..flume import analysis as wa

        sc = self.scene
        out = {"wave_scene": sc.to_dict(),
               "gauge_method": "surface: highest colour C = 1/2 crossing; volume: integral of C over the column minus its rest value"}
        t = np.array(self.t)
        eta = np.array(self.eta)
        eta_v = np.array(self.eta_volume)
        if self.cfg.waves.kind == "jonswap":
            return {**out, **wa.irregular_wave_summary(t, eta, eta_v, sc)}
        if self.flap_rows:
            rows = np.array(self.flap_rows)
            nf = rows.shape[1] // len(FLAP_FIELDS)
            col = {k: rows[:, j * nf:(j + 1) * nf] for j, k in enumerate(FLAP_FIELDS)}
            flaps = flap_power_summary(t, col["angle_rad"], col["energy_j"], col["pto_damping"], sc,
                                       eta if self.t else None, self.cfg.sph.rho0_kg_m3, self.cfg.sph.gravity_m_s2)
            if flaps["power_periods"] != 0:
                flaps["linear_theory_isolated_flap"] = isolated_flap_reference(self.cfg.flaps, sc, col["pto_damping"][-1])
            out.update(flaps)
        out.update(wa.regular_wave_summary(t, eta, eta_v, np.array(self.profile_eta), np.array(self.profile_volume), sc,
                                           self.cfg.sph.gravity_m_s2))
        return out
