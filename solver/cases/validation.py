"""The validation cases of the SPH core: still water (hydrostatic) and the dam break (Martin & Moyce 1952)."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..core.constants import KIND_FLUID
from .base import CaseState

DATA_DIR = Path(__file__).parent / "data"


def martin_moyce_n2() -> np.ndarray:
    """Martin & Moyce (1952) surge front, n^2 = 2: columns T = t sqrt(2g/a), Z = x_front / a."""
    lines = (DATA_DIR / "martin_moyce_1952_n2.csv").read_text().splitlines()
    rows = [ln.split(",") for ln in lines if ln.strip() and not ln.startswith("#") and not ln.startswith("T")]
    return np.array(rows, dtype=float)


class Hydrostatic(CaseState):
    """Still water: pressure against rho0 g (d - z) below 3 dp, particle displacement after settling."""

    persistent = ("ref_pos", "max_disp_dp", "last")

    def __init__(self, scene):
        cfg, layout = scene.config, scene.layout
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
        fluid = parts["kind"] == KIND_FLUID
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

    def __init__(self, scene):
        cfg, layout = scene.config, scene.layout
        self.cfg = cfg
        self.a = layout.water_length_m
        self.height = layout.water_depth_m
        self.x0 = cfg.tank.x0_m
        self.front: list[list[float]] = []

    def extra_sample_times(self) -> list[float]:
        return []

    def sample(self, t: float, sim) -> dict:
        parts = sim.particles()
        fluid = (parts["kind"] == KIND_FLUID) & (parts["tank"] == 0)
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
