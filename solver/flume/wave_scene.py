"""Wave-flume sizing: from (H, T, d) to tank length, dp, paddle motion, damping zone, gauges.

``size_wave_scene`` fills in what a ``case: waves`` config leaves to the builder and returns the
resolved config together with a :class:`WaveScene` that says what was chosen and why; the structure
positions it places are numbers along the flume (what stands there is ``solver.scene``'s business,
which also checks the flaps against the flume: ``solver.scene.build.resolve_wave_scene``).
Positions are measured from the paddle's rest face (x = tank.x0_m).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from . import wave_theory as wt
from ..config import Config
from ..errors import ConfigError
from .wavemaker import second_order_stroke

EXPERIMENT_TANK_LENGTH_M = 16.7  # Wei et al. (2016) flume
MIN_WAVELENGTH_DP = 10  # fewer particle spacings per wavelength resolve no wave
MIN_HEIGHT_DP = 2  # below this a warning: the tiny smoke scene (configs/tiny) sits at 2
# The side walls stand this many wave heights above the still water (or tank.height_m, if higher): a particle
# above them has left the domain. At 3 H the WC4 flap's spray at nu = 80 reached the wall top (0.895 m against
# 0.889 m) and stopped the H/dp 15 sweep's run (benchmarks/RESULTS.md, "The WC4 single-flap sweep at H/dp 15").
WALL_FREEBOARD_WAVE_HEIGHTS = 4.0


@dataclass
class WaveScene:
    height_m: float
    period_s: float
    depth_m: float
    wavelength_m: float
    kd: float
    group_velocity_m_s: float
    energy_flux_w_m: float  # incident flux E c_g of the target wave (W/m); a JONSWAP sea: summed over its components
    tank_length_m: float
    dp_m: float
    structure_x_m: float
    damping_start_x_m: float
    damping_length_m: float
    gauges_x_m: list[float]
    reflection_gauges: list[int]  # indices into gauges_x_m used for the reflection coefficient
    structure_gauge: int
    profile_gauges_x_m: list[float]  # every L/4 from L/4 to the damping zone (or the first flap)
    flaps_x_m: list[float]  # hinge positions of the flaps from the paddle (before lattice snapping)
    paddle_kind: str
    paddle_amplitudes: list[float]  # rad (flap) or m (piston), of sin(w t), sin(2 w t)
    paddle_omegas_rad_s: list[float]
    paddle_phases_rad: list[float]
    ramp_s: float
    generation: str
    validity_warnings: list[str]

    def to_dict(self) -> dict:
        return dataclasses.asdict(self)


def _replace(cfg: Config, **sections) -> Config:
    out = cfg
    for name, changes in sections.items():
        out = dataclasses.replace(out, **{name: dataclasses.replace(getattr(out, name), **changes)})
    return out


def size_wave_scene(cfg: Config) -> tuple[Config, WaveScene]:
    """The resolved config and the wave scene; the gauges are checked by :func:`check_gauges`."""
    w, d = cfg.waves, cfg.tank.water_depth_m
    g = cfg.sph.gravity_m_s2
    H, T = w.height_m, w.period_s
    k = float(wt.wavenumber(T, d, g))
    L = 2 * math.pi / k
    kd = k * d
    notes = []  # what the scene chose that the user should know; printed by `owsc run`, kept in the summary

    # Particle spacing: from H/dp if asked, never coarser than min_depth_over_dp layers of water.
    dp_asked = H / w.height_over_dp if w.height_over_dp else cfg.sph.dp
    dp = min(dp_asked, d / w.min_depth_over_dp)
    if dp < dp_asked:
        source = f"H / waves.height_over_dp = {dp_asked:.4g} m" if w.height_over_dp else f"sph.dp = {dp_asked:.4g} m"
        notes.append(f"{source} would put fewer than waves.min_depth_over_dp = {w.min_depth_over_dp:g} particle rows "
                     f"in the {d:g} m depth: the run uses dp = {dp:.4g} m")
    if L < MIN_WAVELENGTH_DP * dp:  # checked before the transfer functions, which overflow at such kd
        raise ConfigError("waves.period_s", f"T = {T:g} s gives a {L:.3g} m wavelength in {d:g} m of water, "
                                            f"{L / dp:.2g} particle spacings (dp = {dp:.4g} m); a wave needs at least "
                                            f"{MIN_WAVELENGTH_DP}")
    validity = wt.check_validity(H, T, d, g, warn=False)
    if H / dp < MIN_HEIGHT_DP:
        notes.append(f"H/dp = {H / dp:.3g} < {MIN_HEIGHT_DP}: the wave height spans fewer than {MIN_HEIGHT_DP} particle "
                     f"spacings (dp = {dp:.4g} m), too few to resolve it (the convergence series starts at H/dp 5)")

    x_struct = w.structure_distance_wavelengths * L
    damp_len = w.damping_length_wavelengths * L
    gap = w.structure_to_damping_wavelengths * L
    f = cfg.flaps
    flap_span = (f.count - 1) * f.spacing_wavelengths * L if f.count > 1 and f.x_m is None else 0.0
    if f.count and f.x_m is not None:
        flap_span = max(f.x_m) - x_struct
    sized_length = x_struct + flap_span + gap + damp_len
    if w.sizing == "sized":
        length = sized_length
        waves_only = x_struct + gap + damp_len
        if length > 2 * waves_only:  # the flaps more than double the tank (and the particles)
            placed = (f"flaps.x_m up to {max(f.x_m):.3g} m from the paddle" if f.x_m is not None else
                      f"flaps.count = {f.count} at flaps.spacing_wavelengths = {f.spacing_wavelengths:g} L")
            notes.append(f"{placed} sizes the tank at {length:.3g} m, {length / waves_only:.1f} x the "
                         f"{waves_only:.3g} m the waves alone need, with as many times the particles")
    elif w.sizing == "experiment":
        length = EXPERIMENT_TANK_LENGTH_M
    else:
        length = cfg.tank.length_m
    # Without flap positions the structure position and the damping zone must fit; flaps are checked below.
    need = damp_len if (f.count and f.x_m is not None) else x_struct + damp_len
    if need > length:
        field = {"fixed": "tank.length_m", "experiment": "waves.sizing"}.get(w.sizing, "waves.damping_length_wavelengths")
        what = f"a {damp_len:.2f} m damping zone (waves.damping_length_wavelengths = {w.damping_length_wavelengths:g} L)"
        if need > damp_len:
            what = (f"the structure at {x_struct:.2f} m (waves.structure_distance_wavelengths = "
                    f"{w.structure_distance_wavelengths:g} L, L = {L:.3f} m) and " + what)
        raise ConfigError(field, f"a {length:.2f} m tank (waves.sizing = {w.sizing}) cannot hold {what}")
    damp_start = length - damp_len

    first_structure = min(f.x_m) if (f.count and f.x_m is not None) else x_struct
    if w.gauges_x_m is not None:
        gauges = list(w.gauges_x_m)
        structure_gauge = min(range(len(gauges)), key=lambda i: abs(gauges[i] - x_struct))
        reflection = list(range(len(gauges))) if len(gauges) >= 2 else []
    else:
        # Mansard & Funke (1980) spacings: x12 = L/10, L/6 < x13 < L/3 (here L/4), ahead of the damping zone.
        if f.count:
            # Flaps: a 3-gauge array ahead of the first flap separates the incident and reflected waves.
            x1 = first_structure - 0.75 * L
            gauges = [x1 + L / 4, x1, x1 + L / 10]
            structure_gauge, reflection = 0, [1, 2, 0]
        else:
            x1 = x_struct + 0.25 * L if damp_start - (x_struct + 0.5 * L) > 0 else x_struct
            gauges = [x_struct, x1, x1 + L / 10, x1 + L / 4]
            structure_gauge, reflection = 0, [1, 2, 3]

    omega = 2 * math.pi / T
    phases = None
    # The paddle is designed for H_gen; the calibration (solver.running.calibration) chooses the scale so
    # that the wave arriving at the structure, after the flume's losses, has the target H.
    H_gen = H * w.generation_height_scale
    if w.kind == "jonswap":
        if w.order != 1:
            raise ConfigError("waves.order", "JONSWAP seas are generated at first order; set waves.order=1")
        a, omegas_arr, phases_arr = wt.jonswap_components(H_gen, T, w.gamma, w.components, w.seed)
        kd_i = wt.wavenumber(2 * math.pi / omegas_arr, d, g) * d
        if w.paddle == "flap":
            amps = np.arctan(2 * a / wt.flap_height_to_stroke(kd_i) / (2 * d))
        else:
            amps = a / wt.piston_height_to_stroke(kd_i)
        # Plain floats: the resolved config and the scene are written as YAML and JSON.
        amps, omegas, phases = ([float(v) for v in arr] for arr in (amps, omegas_arr, phases_arr))
        # The sea's flux is its components' sum, rho g a_i^2 / 2 c_g(omega_i) (half that of a regular
        # wave of height Hm0: E = rho g Hm0^2 / 16).
        a_target = a / w.generation_height_scale  # the sea the flux is of: the target's
        flux = float(np.sum(0.5 * cfg.sph.rho0_kg_m3 * g * a_target**2 * wt.group_velocity(2 * math.pi / omegas_arr, d, g)))
        generation = f"first-order JONSWAP ({w.components} components, gamma {w.gamma}, seed {w.seed}), {w.paddle}"
    elif w.order == 2:
        # Schaffer (1996) with 200 local modes: the 2 omega paddle motion that cancels the free wave.
        second = second_order_stroke(H_gen, T, d, w.paddle, g=g)
        x_amps, phases = second.sine_series()
        x_amps[1] *= w.second_order_scale
        omegas = [omega, 2 * omega]
        if w.paddle == "flap":  # the face is x = (z + d) tan(theta): X0 = d tan(theta)
            amps = [math.atan(x_amps[0] / d), x_amps[1] / d]
        else:
            amps = x_amps
        generation = (f"second-order {w.paddle} (Schaffer 1996, 200 local modes; an uncorrected paddle "
                      f"would add a {second.free_wave_amplitude_uncorrected_m * 1000:.1f} mm free 2nd harmonic)")
    elif w.paddle == "flap":
        stroke = H_gen / float(wt.flap_height_to_stroke(kd))
        amps, omegas = [math.atan(stroke / (2 * d))], [omega]
        generation = "first-order flap (Biesel transfer function), hinge at the bed"
    else:
        stroke = H_gen / float(wt.piston_height_to_stroke(kd))
        amps, omegas = [stroke / 2], [omega]
        generation = "first-order piston (Biesel transfer function)"

    if w.generation_height_scale != 1.0:
        generation += f"; designed for {w.generation_height_scale:.4g} x the target height (calibrated)"
    warnings_list = list(validity.warnings) + notes
    height = max(cfg.tank.height_m, d + WALL_FREEBOARD_WAVE_HEIGHTS * H)
    resolved = _replace(
        cfg,
        tank={"length_m": length, "height_m": height, "water_length_m": None},
        sph={"dp": dp},
        paddle={"kind": w.paddle, "amplitude": amps[0], "period_s": T, "phase_rad": 0.0,
                "ramp_s": w.ramp_periods * T, "hinge_z_m": 0.0},
    )
    scene = WaveScene(
        height_m=H, period_s=T, depth_m=d, wavelength_m=L, kd=kd,
        group_velocity_m_s=float(wt.group_velocity(T, d, g)),
        energy_flux_w_m=flux if w.kind == "jonswap" else float(wt.energy_flux(H, T, d, cfg.sph.rho0_kg_m3, g)),
        tank_length_m=length, dp_m=dp, structure_x_m=x_struct, damping_start_x_m=damp_start,
        damping_length_m=damp_len, gauges_x_m=gauges, reflection_gauges=reflection,
        structure_gauge=structure_gauge,
        flaps_x_m=([float(x) for x in f.x_m] if f.x_m is not None else
                   [x_struct + i * f.spacing_wavelengths * L for i in range(f.count)]),
        profile_gauges_x_m=[float(x) for x in np.arange(0.25 * L, (first_structure - 0.2 * L if f.count else damp_start) - 1e-9,
                                                         0.25 * L)],
        paddle_kind=w.paddle, paddle_amplitudes=amps,
        paddle_omegas_rad_s=omegas, ramp_s=w.ramp_periods * T,
        paddle_phases_rad=phases if phases is not None else [0.0] * len(amps), generation=generation,
        validity_warnings=warnings_list)
    return resolved, scene


def check_gauges(cfg: Config, scene: WaveScene) -> None:
    """Raises ConfigError naming the field that placed a gauge outside the tank."""
    w, f = cfg.waves, cfg.flaps
    gauges, length, L = scene.gauges_x_m, scene.tank_length_m, scene.wavelength_m
    for i, xg in enumerate(gauges):
        if not 0 < xg < length:
            if w.gauges_x_m is not None:
                raise ConfigError(f"waves.gauges_x_m[{i}]", f"{xg} m lies outside the {length:.3f} m tank")
            # Placed by the scene, from the first flap or the structure position: name what placed them.
            if f.count:
                field = (f"flaps.x_m[{f.x_m.index(min(f.x_m))}]" if f.x_m is not None
                         else "waves.structure_distance_wavelengths")
                where = f"the reflection gauges stand up to 0.75 L = {0.75 * L:.3f} m ahead of the first flap"
            else:
                field = "waves.structure_distance_wavelengths"
                where = f"the gauges stand from the structure position to L/4 = {0.25 * L:.3f} m after it"
            raise ConfigError(field, f"a wave gauge placed from it would lie at {xg:.3f} m, outside the {length:.3f} m "
                                     f"tank ({where}); change it, or place the gauges with waves.gauges_x_m")
