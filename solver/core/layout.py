"""What the core is built from: one tank's particles and bodies as laid out on the host (numpy).

``solver.scene.tank`` fills a :class:`TankLayout` from a config; ``solver.core.model.build`` puts copies
of it on the device. The hydrostatic start density is the equation of state's, so it lives here.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..config import Config
from .constants import EOS_GAMMA, eos_stiffness_pa, sound_speed_m_s


@dataclass
class BodyLayout:
    """A boundary body: prescribed motion (ramped sum of sines, amplitude in m or rad) or hinged.

    A hinged body (``MOTION_HINGED``) turns about ``pivot_m`` under the fluid, its weight and the PTO.
    """

    motion_kind: int
    pivot_m: tuple[float, float]
    amplitudes: list[float]
    omegas_rad_s: list[float]
    phases_rad: list[float]
    ramp_s: float
    inertia_kg_m2: float = 0.0  # about the pivot, per m of width
    mass_kg: float = 0.0
    cg_m: tuple[float, float] = (0.0, 0.0)  # body frame: (across, above the pivot)
    angle_limit_rad: float = 0.0  # 0 = no end stops
    pto_damping: float = 0.0  # N m s/rad per m
    start_angle_rad: float = 0.0  # hinged bodies: angle and rate at t = 0
    start_omega_rad_s: float = 0.0


@dataclass
class TankLayout:
    """One tank: particle positions, kinds, bodies, and the boxes used for the grid and checks."""

    pos: np.ndarray  # (n, 2) float64, m: body particles in their body frame (angle 0)
    kind: np.ndarray  # (n,) int32
    body_of: np.ndarray  # (n,) int32, -1 where not on a body
    rho: np.ndarray  # (n,) float32, initial density (hydrostatic)
    bodies: list[BodyLayout]
    grid_lo: tuple[float, float]  # lower-left corner of the cell grid, m
    grid_hi: tuple[float, float]
    fluid_bounds: tuple[float, float, float]  # xmin, xmax, zmin a fluid particle must stay within, m
    damping: tuple[float, float]  # (x where the damping zone starts, its length), m; length 0 = none
    water_depth_m: float  # depth as laid out (whole particle rows)
    water_length_m: float
    start_pos: np.ndarray | None = None  # (n, 2) positions at t = 0 where bodies start turned; None = pos
    start_vel: np.ndarray | None = None  # (n, 2) velocities at t = 0 (m/s); None = at rest


def hydrostatic_density(depth_below_surface_m: np.ndarray, cfg: Config) -> np.ndarray:
    """Density that gives p = rho0 g (depth) through the Cole EOS (EOS_GAMMA)."""
    rho0 = cfg.sph.rho0_kg_m3
    c0 = sound_speed_m_s(cfg.sph.coef_sound, cfg.sph.gravity_m_s2, cfg.tank.water_depth_m)
    b = eos_stiffness_pa(c0, rho0)
    p = rho0 * cfg.sph.gravity_m_s2 * np.maximum(depth_below_surface_m, 0.0)
    return rho0 * (1.0 + p / b) ** (1.0 / EOS_GAMMA)
