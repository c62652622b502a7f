"""Free decay of kicked flaps in still water: angle records against the linear estimate."""

from __future__ import annotations

import math

import numpy as np

from ..bodies.flap_power import first_swing
from .base import CaseState


class FreeDecay(CaseState):
    """Kicked flaps in still water: natural period and decay rate against the added-inertia estimate."""

    persistent = ("rows",)

    def __init__(self, scene):
        self.cfg = scene.config
        self.depth = scene.layout.water_depth_m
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
        from ..bodies.flap_theory import free_decay_estimate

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
