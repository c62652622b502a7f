"""Model (immutable scene), State (what changes) and Control (inputs) of a batch of SPH tanks.

Particle arrays of :class:`State` are kept sorted by cell and are reordered every sort; ``pid``
maps each slot back to the particle's original index, which indexes the Model's per-particle
arrays. Every tank of a batch has the same layout (same particle count, same grid shape).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import warp as wp

from ..config import Config
from ..errors import ConfigError
from .kernels.common import DDT_FOURTAKAS, DDT_MOLTENI, DDT_NONE, DDT_RENORMALIZED, SphParams
from .constants import (CLOCK_COLUMNS, KIND_FLUID, KIND_HINGED, MOTION_HINGED, eos_stiffness_pa, kernel_support, smoothing_length,
                        sound_speed_m_s)
from .layout import TankLayout

DDT_KINDS = {"none": DDT_NONE, "renormalized": DDT_RENORMALIZED, "fourtakas": DDT_FOURTAKAS, "molteni": DDT_MOLTENI}
MAX_HARMONICS = 4


@dataclass(frozen=True)
class Model:
    config: Config
    device: wp.context.Device
    params: SphParams
    n_tanks: int
    n_per_tank: int
    n_fluid_per_tank: int
    dp: float
    h: float
    c0: float
    layout: TankLayout  # one tank's layout (host copy; every tank of the batch is a copy of it)
    # per particle, original order
    world: wp.array
    body_of: wp.array
    ref_pos: wp.array
    # per tank
    grid_origin: wp.array
    bounds: wp.array
    damping: wp.array  # vec2d per tank: (x where the damping zone starts, its length), m
    # per body (all tanks together: body index = tank * bodies_per_tank + b)
    body_pivot: wp.array
    bodies_per_tank: int
    # hinged bodies (flaps); zeros for prescribed bodies
    body_inertia: wp.array  # kg m^2 per m, about the hinge
    body_mass: wp.array  # kg per m
    body_cg: wp.array  # vec2, centre of mass in the body frame (across, above the hinge), m
    body_angle_limit: wp.array  # rad, 0 = no end stops
    body_particles: wp.array  # vec2i per body: [first, last + 1) particle ids of its hinged particles (0, 0: none)
    flap_bodies: tuple  # body indices (within a tank) of the flaps, in order from the paddle

    @property
    def n(self) -> int:
        return self.n_tanks * self.n_per_tank

    @property
    def n_fluid(self) -> int:
        return self.n_tanks * self.n_fluid_per_tank

    @property
    def n_bodies(self) -> int:
        return self.n_tanks * self.bodies_per_tank


PARTICLE_FIELDS = ("pos", "vel", "rho", "pos0", "vel0", "rho0", "pid", "kind", "mass")


@dataclass
class ParticleArrays:
    """Per-slot particle data in cell-sorted order. ``*0``: the symplectic predictor's start-of-step values
    (in the workspace buffer; the State's are not kept up to date) or Verlet's previous-step values."""

    pos: wp.array
    vel: wp.array
    rho: wp.array
    pos0: wp.array
    vel0: wp.array
    rho0: wp.array
    pid: wp.array
    kind: wp.array
    mass: wp.array  # kg per m of width: initial density x dp^2, so every particle starts with volume dp^2

    def names(self):
        return PARTICLE_FIELDS

    def assign_from(self, other: "ParticleArrays") -> None:
        """Device copy of every array of ``other`` into this buffer."""
        for name in self.names():
            wp.copy(getattr(self, name), getattr(other, name))

    @staticmethod
    def empty(n: int, device) -> "ParticleArrays":
        return ParticleArrays(
            pos=wp.zeros(n, wp.vec2d, device=device), vel=wp.zeros(n, wp.vec2, device=device),
            rho=wp.zeros(n, float, device=device), pos0=wp.zeros(n, wp.vec2d, device=device),
            vel0=wp.zeros(n, wp.vec2, device=device), rho0=wp.zeros(n, float, device=device),
            pid=wp.zeros(n, wp.int32, device=device), kind=wp.zeros(n, wp.int32, device=device),
            mass=wp.zeros(n, float, device=device))


@dataclass
class State:
    """Everything that changes in time: particles, each tank's device clock, body poses.

    After every sort the slots of tank w are the contiguous range [w n_per_tank, (w + 1) n_per_tank)
    (cell keys start with the tank index), which is what lets one tank be saved or restored alone.
    """

    particles: ParticleArrays
    clock: wp.array  # float64 (tanks, CLOCK_COLUMNS): [t, dt, t_end, dt_prev] of each tank (s)
    steps: wp.array  # int32 (tanks,): time steps each tank has taken (dt > 0)
    batch_steps: wp.array  # int32 [steps launched for the whole batch]
    body_disp: wp.array  # vec2d per body (m)
    body_angle: wp.array  # float64 per body (rad)
    body_lin_vel: wp.array  # vec2 per body (m/s)
    body_omega: wp.array  # float per body (rad/s)
    body_angle0: wp.array  # float64, start-of-step angle of hinged bodies (rad)
    body_omega0: wp.array  # float, start-of-step rate of hinged bodies (rad/s)
    body_torque: wp.array  # float, fluid torque about the hinge at the last corrector (N m per m)
    body_energy: wp.array  # float64, energy absorbed by the PTO since t = 0 (J per m)


@dataclass
class Control:
    """Inputs, as device arrays so that a captured graph stays valid after ``.assign()``.

    Prescribed body motion: signal(t) = ramp(t) * sum_k amp[b, k] sin(omega[b, k] t + phase[b, k]).
    """

    motion_kind: wp.array  # int32 per body: 0 none, 1 piston, 2 flap paddle, 3 hinged (dynamic)
    pto_damping: wp.array  # float per body, N m s/rad per m (hinged bodies); .assign() to change it
    amp: wp.array  # (bodies, MAX_HARMONICS) m or rad
    omega: wp.array  # (bodies, MAX_HARMONICS) rad/s
    phase: wp.array  # (bodies, MAX_HARMONICS) rad
    ramp_s: wp.array  # per body (s)


def excluded_max(cfg: Config, n_fluid_per_tank: int) -> int:
    """Fluid particles a tank may exclude before it fails (checks.max_excluded_fraction of its fluid, rounded
    down); -1 where exclusion is off (fraction 0, or too small to allow one particle: the first particle out of
    its band stops the run as without it)."""
    allowed = int(cfg.checks.max_excluded_fraction * n_fluid_per_tank)
    return allowed if allowed > 0 else -1


def make_params(cfg: Config, ncx: int, ncz: int, n_fluid_per_tank: int = 0) -> SphParams:
    s = cfg.sph
    dp = s.dp
    h = smoothing_length(dp, s.coef_h)
    c0 = sound_speed_m_s(s.coef_sound, s.gravity_m_s2, cfg.tank.water_depth_m)
    p = SphParams()
    p.h = h
    p.inv_h = 1.0 / h
    p.support2 = 4.0 * h * h
    p.rho0 = s.rho0_kg_m3
    p.eos_b = eos_stiffness_pa(c0, s.rho0_kg_m3)
    p.c0 = c0
    p.kernel_norm = 7.0 / (4.0 * math.pi * h * h)
    p.grad_factor = -5.0 * p.kernel_norm / (h * h)
    p.alpha_visc = s.alpha_visc
    p.alpha_visc_bound = s.alpha_visc * s.visco_bound_factor
    p.walls_extrapolated = 1 if s.boundary_density == "extrapolated" else 0
    p.eta2 = 0.01 * h * h
    p.ddt_kind = DDT_KINDS[s.density_diffusion] if s.delta > 0 else DDT_NONE
    p.ddt_coef = s.delta * h * c0
    p.ddt_gz = s.rho0_kg_m3 * s.gravity_m_s2 / p.eos_b
    p.gravity = wp.vec2(0.0, -s.gravity_m_s2)
    p.shift_enabled = 1 if s.shifting.enabled else 0
    p.shift_coef = s.shifting.coefficient
    p.shift_fs_threshold = s.shifting.free_surface_threshold
    p.cfl = s.cfl
    band = cfg.checks.max_density_deviation
    p.rho_min = s.rho0_kg_m3 * (1.0 - band)
    p.rho_max = s.rho0_kg_m3 * (1.0 + band)
    p.excluded_max = excluded_max(cfg, n_fluid_per_tank)
    p.dt_min = cfg.checks.min_dt_fraction * s.cfl * h / c0
    p.cell_reach = cfg.run.cells_per_support
    p.inv_cell = p.cell_reach / kernel_support(dp, s.coef_h)
    p.ncx = ncx
    p.ncz = ncz
    p.ncells = ncx * ncz
    p.verlet_euler_every = s.verlet_euler_every
    p.damping_rate = cfg.waves.damping_strength_per_s
    p.settle_until = cfg.settling.duration_s
    p.settle_rate = 1.0 / cfg.settling.relax_time_s
    return p


def build(cfg: Config, lay: TankLayout, device=None) -> tuple[Model, State, Control]:
    """Puts ``cfg.run.tanks`` copies of the tank laid out in ``lay`` on ``device`` (``cfg``: the resolved config)."""
    device = wp.get_device(device)
    n_tanks = cfg.run.tanks
    npt = len(lay.pos)
    h = smoothing_length(cfg.sph.dp, cfg.sph.coef_h)
    cell = kernel_support(cfg.sph.dp, cfg.sph.coef_h) / cfg.run.cells_per_support
    ncx = int(math.ceil((lay.grid_hi[0] - lay.grid_lo[0]) / cell))
    ncz = int(math.ceil((lay.grid_hi[1] - lay.grid_lo[1]) / cell))
    if n_tanks * npt >= 2**31 - 1:
        raise ConfigError("run.tanks", f"{n_tanks} tanks of {npt} particles do not fit 32-bit particle ids; "
                                       "use fewer tanks or a larger sph.dp")
    if n_tanks * ncx * ncz >= 2**31 - 1:
        raise ConfigError("run.tanks", f"{n_tanks} tanks of {ncx} x {ncz} cells do not fit the 32-bit cell keys; "
                                       "use fewer tanks, a larger sph.dp or a smaller run.cells_per_support")
    params = make_params(cfg, ncx, ncz, int(np.sum(lay.kind == KIND_FLUID)))

    world = np.repeat(np.arange(n_tanks, dtype=np.int32), npt)
    pos = np.tile(lay.pos, (n_tanks, 1))
    kind = np.tile(lay.kind, n_tanks)
    nb = len(lay.bodies)
    body_of = np.tile(lay.body_of, n_tanks)
    body_of = np.where(body_of >= 0, body_of + world * nb, -1).astype(np.int32)
    rho = np.tile(lay.rho, n_tanks)

    fb = lay.fluid_bounds
    grid_top = lay.grid_lo[1] + ncz * cell  # where compute_cell_keys' grid ends (at or above the walls' top)
    bounds = np.array([[fb[0], fb[1], fb[2], grid_top]] * n_tanks, np.float64)
    origin = np.array([lay.grid_lo] * n_tanks, np.float64)

    def per_body(attr, dtype, width=None):
        """One entry per body of every tank (tank-major), from the layout's BodyLayout field ``attr``."""
        a = np.array([getattr(b, attr) for b in lay.bodies] * n_tanks, dtype)
        return a.reshape(-1, width) if width else a

    pivots = per_body("pivot_m", np.float64, 2)
    inertia, bmass = per_body("inertia_kg_m2", np.float32), per_body("mass_kg", np.float32)
    cg, limit = per_body("cg_m", np.float32, 2), per_body("angle_limit_rad", np.float32)
    pto = per_body("pto_damping", np.float32)
    motion_kind = per_body("motion_kind", np.int32)
    n_harm = max([MAX_HARMONICS] + [len(b.amplitudes) for b in lay.bodies])
    amp = np.zeros((nb * n_tanks, n_harm), np.float32)
    omg = np.zeros_like(amp)
    phs = np.zeros_like(amp)
    ramp = np.zeros(nb * n_tanks, np.float32)
    for w in range(n_tanks):
        for b, body in enumerate(lay.bodies):
            k = len(body.amplitudes)
            amp[w * nb + b, :k] = body.amplitudes
            omg[w * nb + b, :k] = body.omegas_rad_s
            phs[w * nb + b, :k] = body.phases_rad
            ramp[w * nb + b] = body.ramp_s

    # A hinged body's particles are one contiguous block of ids (solver.scene.tank lays each flap out at once);
    # tank w's copy of it is offset by w n_per_tank.
    one_tank = np.zeros((nb, 2), np.int64)
    for b in range(nb):
        ids = np.nonzero((lay.body_of == b) & (lay.kind == KIND_HINGED))[0]
        if len(ids):
            if ids[-1] - ids[0] + 1 != len(ids):
                raise ValueError(f"the particles of body {b} are not one block of ids")
            one_tank[b] = (ids[0], ids[-1] + 1)
    offsets = np.repeat(np.arange(n_tanks, dtype=np.int64) * npt, nb)[:, None]  # an empty range stays empty
    body_particles = (np.tile(one_tank, (n_tanks, 1)) + offsets).astype(np.int32)

    dev = device
    nbt = max(nb * n_tanks, 1)  # keep arrays non-empty so kernels always have something to bind

    def pad(a, shape_tail=()):
        return a if len(a) else np.zeros((1,) + shape_tail, a.dtype)

    model = Model(
        config=cfg, device=dev, params=params, n_tanks=n_tanks, n_per_tank=npt,
        n_fluid_per_tank=int(np.sum(lay.kind == KIND_FLUID)), dp=cfg.sph.dp, h=h, c0=params.c0,
        layout=lay,
        world=wp.array(world, wp.int32, device=dev), body_of=wp.array(body_of, wp.int32, device=dev),
        ref_pos=wp.array(pos, wp.vec2d, device=dev),  # body frame of body particles (angle 0)
        grid_origin=wp.array(origin, wp.vec2d, device=dev), bounds=wp.array(bounds, wp.vec4d, device=dev),
        damping=wp.array(np.array([lay.damping] * n_tanks, np.float64), wp.vec2d, device=dev),
        body_pivot=wp.array(pad(pivots, (2,)), wp.vec2d, device=dev), bodies_per_tank=nb,
        body_inertia=wp.array(pad(inertia), float, device=dev), body_mass=wp.array(pad(bmass), float, device=dev),
        body_cg=wp.array(pad(cg, (2,)), wp.vec2, device=dev), body_angle_limit=wp.array(pad(limit), float, device=dev),
        body_particles=wp.array(pad(body_particles, (2,)), wp.vec2i, device=dev),
        flap_bodies=tuple(i for i, b in enumerate(lay.bodies) if b.motion_kind == MOTION_HINGED),
    )
    n = model.n
    if lay.start_pos is not None:  # bodies start turned: particles where they are, ref_pos stays the body frame
        pos = np.tile(lay.start_pos, (n_tanks, 1))
    vel = np.zeros((n, 2), np.float32) if lay.start_vel is None else np.tile(lay.start_vel, (n_tanks, 1)).astype(np.float32)
    particles = ParticleArrays(
        pos=wp.array(pos, wp.vec2d, device=dev), vel=wp.array(vel, wp.vec2, device=dev),
        rho=wp.array(rho, float, device=dev), pos0=wp.array(pos, wp.vec2d, device=dev),
        vel0=wp.array(vel, wp.vec2, device=dev), rho0=wp.array(rho, float, device=dev),
        pid=wp.array(np.arange(n, dtype=np.int32), wp.int32, device=dev), kind=wp.array(kind, wp.int32, device=dev),
        mass=wp.array(rho * cfg.sph.dp**2, float, device=dev))
    angle_start = pad(per_body("start_angle_rad", np.float64))
    omega_start = pad(per_body("start_omega_rad_s", np.float32))
    state = State(
        particles=particles,
        clock=wp.zeros((n_tanks, CLOCK_COLUMNS), wp.float64, device=dev),
        steps=wp.zeros(n_tanks, wp.int32, device=dev), batch_steps=wp.zeros(1, wp.int32, device=dev),
        body_disp=wp.zeros(nbt, wp.vec2d, device=dev), body_angle=wp.array(angle_start, wp.float64, device=dev),
        body_lin_vel=wp.zeros(nbt, wp.vec2, device=dev), body_omega=wp.array(omega_start, float, device=dev),
        body_angle0=wp.zeros(nbt, wp.float64, device=dev), body_omega0=wp.zeros(nbt, float, device=dev),
        body_torque=wp.zeros(nbt, float, device=dev), body_energy=wp.zeros(nbt, wp.float64, device=dev))
    control = Control(
        motion_kind=wp.array(pad(motion_kind), wp.int32, device=dev),
        pto_damping=wp.array(pad(pto), float, device=dev),
        amp=wp.array(pad(amp, (n_harm,)), float, device=dev),
        omega=wp.array(pad(omg, (n_harm,)), float, device=dev),
        phase=wp.array(pad(phs, (n_harm,)), float, device=dev),
        ramp_s=wp.array(pad(ramp), float, device=dev))
    return model, state, control
