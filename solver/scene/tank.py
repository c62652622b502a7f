"""Particle layout of a tank scene (numpy, host side): fluid block, DBC walls, optional paddle, flaps.

Conventions: x along the tank, z up, the bed face at z = 0 and the left wall face at x = x0.
Fluid particles sit at (i + 1/2) dp from the faces; boundary layers at -(k + 1/2) dp behind them,
so the gap between the first fluid and first boundary particle is dp, as in the fluid lattice.
"""

from __future__ import annotations

import math

import numpy as np

from ..bodies import flaps
from ..config import Config
from ..core.constants import (KIND_FLUID, KIND_HINGED, KIND_MOVING, KIND_WALL, MOTION_FLAP, MOTION_HINGED,
                              MOTION_PISTON, kernel_support)
from ..core.layout import BodyLayout, TankLayout, hydrostatic_density
from ..errors import ConfigError


PADDLE_SEAL_RADIUS_DP = 2.0  # paddle.hinge_seal: radius of the half-disc below the hinge, in particle spacings


def wall_layers_for(cfg: Config) -> int:
    """Enough layers that a fluid particle at the wall sees a full kernel support of boundary."""
    if cfg.tank.wall_layers is not None:
        return cfg.tank.wall_layers
    support = kernel_support(1.0, cfg.sph.coef_h)  # 2h in units of dp
    return max(2, int(math.ceil(support - 0.5)))


def _lattice(nx: int, nz: int, x_start: float, z_start: float, dp: float) -> np.ndarray:
    ix, iz = np.meshgrid(np.arange(nx), np.arange(nz), indexing="ij")
    return np.column_stack([x_start + (ix.ravel() + 0.5) * dp, z_start + (iz.ravel() + 0.5) * dp])


def paddle_excursion_m(cfg: Config, wave_scene=None) -> float:
    """How far (m) the paddle face reaches into the tank beyond its rest position, at its largest stroke."""
    pd = cfg.paddle
    if pd.kind == "none":
        return 0.0
    amps = list(wave_scene.paddle_amplitudes) if wave_scene is not None else [pd.amplitude]
    if pd.kind == "piston":
        return sum(abs(a) for a in amps)
    return (cfg.tank.height_m - pd.hinge_z_m) * math.sin(min(sum(abs(a) for a in amps), math.pi / 2))


def hinge_positions_m(cfg, wave_scene) -> list[float]:
    """Hinge x of each flap from the paddle face (m), before snapping to the particle lattice."""
    if cfg.flaps.x_m is not None:
        return list(cfg.flaps.x_m)
    if wave_scene is None:
        raise ValueError("flaps without flaps.x_m need a waves case to place them (structure position)")
    return list(wave_scene.flaps_x_m)


def flap_hinges_m(cfg: Config, wave_scene=None) -> list[float]:
    """Hinge x of each flap (m, world frame) on a lattice line, so that its particles sit symmetrically.

    Raises ConfigError naming ``flaps.x_m`` (for flaps the waves case places: the field that placed
    them) where a flap's footprint reaches the paddle's stroke or the far wall, or comes closer to a
    neighbour's than 2 dp (a column of water between them; closer, the bodies and particles overlap).
    """
    t, dp, f = cfg.tank, cfg.sph.dp, cfg.flaps
    x0, length = t.x0_m, round(t.length_m / dp) * dp
    given = f.x_m is not None
    wanted = hinge_positions_m(cfg, wave_scene)
    snapped = [round(x / dp) * dp for x in wanted]
    half = flaps.footprint_half_width(f)
    lo, hi = paddle_excursion_m(cfg, wave_scene) + half, length - half
    for i, (xw, xs) in enumerate(zip(wanted, snapped)):
        if not lo < xs < hi:
            field = f"flaps.x_m[{i}]" if given else ("waves.structure_distance_wavelengths" if i == 0 else "flaps.spacing_wavelengths")
            raise ConfigError(field, f"flap {i} at x = {xw:.3f} m does not fit in the {length:.3f} m tank: its "
                                     f"{2 * half:.3f} m wide footprint needs {lo:.3f} m < x < {hi:.3f} m "
                                     "(clear of the paddle's stroke and the far wall)")
    order = sorted(range(len(snapped)), key=lambda i: snapped[i])
    min_spacing = 2 * half + 2 * dp
    for a, b in zip(order, order[1:]):
        if snapped[b] - snapped[a] < min_spacing - 1e-9 * dp:
            field = "flaps.x_m" if given else "flaps.spacing_wavelengths"
            raise ConfigError(field, f"flaps {a} and {b} at x = {wanted[a]:.3f} m and {wanted[b]:.3f} m overlap: the "
                                     f"minimum spacing is {min_spacing:.3f} m (the {2 * half:.3f} m footprint plus "
                                     f"2 dp = {2 * dp:.3f} m of water between them)")
    return [x0 + x for x in snapped]


def paddle_seal_mask(points: np.ndarray, hinge_m: tuple[float, float], radius_m: float) -> np.ndarray:
    """Bed points in the half-disc below a flap paddle's hinge (paddle.hinge_seal).

    The paddle is the left wall above a hinge on the bed face, turning about its own face. Tipped
    forward by theta, its bottom face lifts r sin(theta) above the bed at r behind the hinge, and
    fluid at the hinge flows into that wedge (with extrapolated walls, out through the bed:
    benchmarks/RESULTS.md). When the paddle also owns this half-disc, moving and fixed particles
    meet only on its arc, round the hinge, so turning opens no gap there: the wedge behind is shut
    off from the fluid, and the disc's top in front of the hinge rocks with the paddle as an open
    dimple or bump r sin(theta) deep.
    """
    rx, rz = points[:, 0] - hinge_m[0], points[:, 1] - hinge_m[1]
    return (rz < 0) & (np.hypot(rx, rz) <= radius_m * (1 + flaps.EDGE_TOLERANCE))


def build_tank(cfg: Config, wave_scene=None) -> TankLayout:
    """Particles of one tank; ``wave_scene`` (solver.flume.wave_scene.WaveScene) sets paddle harmonics and damping."""
    t, dp = cfg.tank, cfg.sph.dp
    layers = wall_layers_for(cfg)
    x0 = t.x0_m
    n_len = int(round(t.length_m / dp))
    n_height = int(round(t.height_m / dp))
    # Particle ids and cell keys are 32-bit: refuse before numpy tries to lay out billions of particles.
    lattice = (n_len + 2 * layers) * (n_height + layers)
    if lattice >= 2**31 - 1:
        raise ConfigError("sph.dp", f"dp = {dp:g} m lays out about {lattice:.3g} particle sites in the "
                                    f"{t.length_m:g} x {t.height_m:g} m tank, more than 32-bit particle ids hold")
    n_water_x = int(round((t.water_length_m or t.length_m) / dp))
    n_water_z = int(round(t.water_depth_m / dp))
    depth = n_water_z * dp
    x_end = x0 + n_len * dp

    fluid = _lattice(n_water_x, n_water_z, x0, 0.0, dp)
    bed = _lattice(n_len + 2 * layers, layers, x0 - layers * dp, -layers * dp, dp)
    left = _lattice(layers, n_height, x0 - layers * dp, 0.0, dp)
    right = _lattice(layers, n_height, x_end, 0.0, dp)

    pd = cfg.paddle
    bodies: list[BodyLayout] = []
    left_kind = np.full(len(left), KIND_WALL, np.int32)
    bed_kind = np.full(len(bed), KIND_WALL, np.int32)
    excursion = paddle_excursion_m(cfg, wave_scene)
    if pd.kind != "none":
        amps, omegas = [pd.amplitude], [2.0 * math.pi / pd.period_s]
        phases = [pd.phase_rad]
        if wave_scene is not None:
            amps, omegas = list(wave_scene.paddle_amplitudes), list(wave_scene.paddle_omegas_rad_s)
            phases = list(wave_scene.paddle_phases_rad)
        if pd.kind == "piston":
            moving = np.ones(len(left), bool)
            bodies.append(BodyLayout(MOTION_PISTON, (x0, 0.0), amps, omegas, phases, pd.ramp_s))
        else:
            moving = left[:, 1] >= pd.hinge_z_m
            bodies.append(BodyLayout(MOTION_FLAP, (x0, pd.hinge_z_m), amps, omegas, phases, pd.ramp_s))
            if pd.hinge_seal:
                bed_kind[paddle_seal_mask(bed, (x0, pd.hinge_z_m), PADDLE_SEAL_RADIUS_DP * dp)] = KIND_MOVING
        left_kind[moving] = KIND_MOVING

    parts = [fluid, bed, left, right]
    kinds = [np.full(len(fluid), KIND_FLUID, np.int32), bed_kind, left_kind, np.full(len(right), KIND_WALL, np.int32)]
    owners = [np.full(len(fluid), -1, np.int32), np.where(bed_kind == KIND_MOVING, 0, -1).astype(np.int32),
              np.where(left_kind == KIND_MOVING, 0, -1).astype(np.int32), np.full(len(right), -1, np.int32)]
    if cfg.flaps.count:
        props = flaps.properties(cfg.flaps)
        taken = set()
        for i, hinge_x in enumerate(flap_hinges_m(cfg, wave_scene)):
            base, moving = flaps.flap_particles(cfg.flaps, hinge_x, x0, dp, t.height_m)
            for pts in ((base, moving) if cfg.flaps.initial_angle_rad == 0.0 else (base,)):
                taken.update(zip(np.rint((pts[:, 0] - x0) / dp - 0.5).astype(int), np.rint(pts[:, 1] / dp - 0.5).astype(int)))
            damping_value = cfg.pto.damping[i] if len(cfg.pto.damping) > 1 else cfg.pto.damping[0]
            bodies.append(BodyLayout(MOTION_HINGED, (hinge_x, cfg.flaps.hinge_height_m), [], [], [], 0.0,
                                     inertia_kg_m2=props.inertia_hinge_kg_m2, mass_kg=props.mass_kg,
                                     cg_m=props.centre_of_mass_m, angle_limit_rad=cfg.flaps.angle_limit_rad or 0.0,
                                     pto_damping=damping_value, start_angle_rad=cfg.flaps.initial_angle_rad,
                                     start_omega_rad_s=cfg.flaps.initial_omega_rad_s))
            parts += [base, moving]
            kinds += [np.full(len(base), KIND_WALL, np.int32), np.full(len(moving), KIND_HINGED, np.int32)]
            owners += [np.full(len(base), -1, np.int32), np.full(len(moving), len(bodies) - 1, np.int32)]
        keys = zip(np.rint((fluid[:, 0] - x0) / dp - 0.5).astype(int), np.rint(fluid[:, 1] / dp - 0.5).astype(int))
        keep = np.array([k not in taken for k in keys], bool)
        if cfg.flaps.initial_angle_rad != 0.0:
            # Turned start: clear the fluid from the swept section too (half a spacing around it).
            for body in bodies:
                if body.motion_kind == MOTION_HINGED:
                    local = flaps.to_body_frame(fluid, body.pivot_m, cfg.flaps.initial_angle_rad)
                    keep &= ~flaps.inside_moving_part(cfg.flaps, local[:, 0], local[:, 1], dp / 2)
        parts[0], kinds[0], owners[0] = fluid[keep], kinds[0][keep], owners[0][keep]
    pos = np.concatenate(parts)
    kind = np.concatenate(kinds)
    body_of = np.concatenate(owners)
    start_pos = None
    if cfg.flaps.count and cfg.flaps.initial_angle_rad != 0.0:
        start_pos = pos.copy()
        for b, body in enumerate(bodies):
            if body.motion_kind == MOTION_HINGED:
                sel = body_of == b
                start_pos[sel] = flaps.from_body_frame(pos[sel] - np.array(body.pivot_m), body.pivot_m, cfg.flaps.initial_angle_rad)

    # Hydrostatic start: fluid by its depth; boundary particles under the water column likewise,
    # the rest (dry walls) at rest density so that they do not push on an arriving front.
    depth_below = depth - pos[:, 1]
    under_water = (pos[:, 0] <= x0 + n_water_x * dp + layers * dp) & (pos[:, 1] <= depth)
    rho = np.where((kind == KIND_FLUID) | under_water, hydrostatic_density(depth_below, cfg), cfg.sph.rho0_kg_m3)

    start_vel = None
    if cfg.case == "standing_wave":  # the linear mode's velocity field at t = 0 (solver.flume.wave_theory)
        from ..flume.wave_theory import standing_wave

        sw = standing_wave(n_len * dp, depth, cfg.standing_wave.mode, cfg.standing_wave.amplitude_m, cfg.sph.gravity_m_s2)
        start_vel = np.zeros_like(pos)
        fl = kind == KIND_FLUID
        start_vel[fl] = sw["velocity"](pos[fl, 0] - x0, pos[fl, 1])

    margin = (layers + 1) * dp + excursion
    two_h = kernel_support(dp, cfg.sph.coef_h)
    tol = cfg.checks.wall_tolerance_dp * dp
    return TankLayout(
        pos=pos, kind=kind, body_of=body_of, rho=rho.astype(np.float32), bodies=bodies,
        grid_lo=(x0 - margin - two_h, -(layers + 1) * dp - two_h),
        grid_hi=(x_end + margin + two_h, t.height_m),
        fluid_bounds=(x0 - excursion - tol, x_end + tol, -tol),
        damping=((x0 + wave_scene.damping_start_x_m, wave_scene.damping_length_m) if wave_scene is not None else (0.0, 0.0)),
        water_depth_m=depth, water_length_m=n_water_x * dp, start_pos=start_pos, start_vel=start_vel,
    )
