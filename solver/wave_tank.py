"""Wave-tank scene resolution: from (H, T, d) to tank length, dp, paddle motion, damping zone, gauges.

``resolve_wave_scene`` fills in what a ``case: waves`` config leaves to the builder and returns
the resolved config together with a :class:`WaveScene` that says what was chosen and why.
Positions are measured from the paddle's rest face (x = tank.x0_m).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from . import wave_theory as wt
from .config import Config
from .errors import ConfigError
from .wavemaker_second_order import second_order_stroke

EXPERIMENT_TANK_LENGTH_M = 16.7  # Wei et al. (2016) flume


@dataclass
class WaveScene:
    height_m: float
    period_s: float
    depth_m: float
    wavelength_m: float
    kd: float
    group_velocity_m_s: float
    energy_flux_w_m: float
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


def resolve_wave_scene(cfg: Config) -> tuple[Config, WaveScene]:
    w, d = cfg.waves, cfg.tank.water_depth_m
    g = cfg.sph.gravity_m_s2
    H, T = w.height_m, w.period_s
    k = float(wt.wavenumber(T, d, g))
    L = 2 * math.pi / k
    kd = k * d
    validity = wt.check_validity(H, T, d, g, warn=False)

    # Particle spacing: from H/dp if asked, never coarser than min_depth_over_dp layers of water.
    dp = H / w.height_over_dp if w.height_over_dp else cfg.sph.dp
    dp = min(dp, d / w.min_depth_over_dp)

    x_struct = w.structure_distance_wavelengths * L
    damp_len = w.damping_length_wavelengths * L
    f = cfg.flaps
    flap_span = (f.count - 1) * f.spacing_wavelengths * L if f.count > 1 and f.x_m is None else 0.0
    if f.count and f.x_m is not None:
        flap_span = max(f.x_m) - x_struct
    sized_length = x_struct + flap_span + w.structure_to_damping_wavelengths * L + damp_len
    if w.sizing == "sized":
        length = sized_length
    elif w.sizing == "experiment":
        length = EXPERIMENT_TANK_LENGTH_M
    else:
        length = cfg.tank.length_m
    if x_struct + damp_len > length:
        raise ConfigError("waves.sizing", f"a {length:.2f} m tank cannot hold the structure at {x_struct:.2f} m "
                                          f"and a {damp_len:.2f} m damping zone")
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
    for i, xg in enumerate(gauges):
        if not 0 < xg < length:
            raise ConfigError(f"waves.gauges_x_m[{i}]", f"{xg} m lies outside the {length:.3f} m tank")

    omega = 2 * math.pi / T
    phases = None
    if w.kind == "jonswap":
        if w.order != 1:
            raise ConfigError("waves.order", "JONSWAP seas are generated at first order; set waves.order=1")
        a, omegas_arr, phases_arr = wt.jonswap_components(H, T, w.gamma, w.components, w.seed)
        kd_i = wt.wavenumber(2 * math.pi / omegas_arr, d, g) * d
        if w.paddle == "flap":
            amps = list(np.arctan(2 * a / wt.flap_height_to_stroke(kd_i) / (2 * d)))
        else:
            amps = list(a / wt.piston_height_to_stroke(kd_i))
        omegas, phases = list(omegas_arr), list(phases_arr)
        generation = f"first-order JONSWAP ({w.components} components, gamma {w.gamma}, seed {w.seed}), {w.paddle}"
    elif w.order == 2:
        # Schaffer (1996) with 200 local modes: the 2 omega paddle motion that cancels the free wave.
        second = second_order_stroke(H, T, d, w.paddle, g=g)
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
        stroke = H / float(wt.flap_height_to_stroke(kd))
        amps, omegas = [math.atan(stroke / (2 * d))], [omega]
        generation = "first-order flap (Biesel transfer function), hinge at the bed"
    else:
        stroke = H / float(wt.piston_height_to_stroke(kd))
        amps, omegas = [stroke / 2], [omega]
        generation = "first-order piston (Biesel transfer function)"

    warnings_list = list(validity.warnings)
    if f.count:
        from .flaps import CHATTER_LIMIT, chatter_number

        chi = chatter_number(f, dp, cfg.sph.coef_h, cfg.sph.cfl, cfg.sph.rho0_kg_m3)
        if chi > CHATTER_LIMIT:
            warnings_list.append(f"flap chatter number {chi:.2f} > {CHATTER_LIMIT}: this light flap may chatter "
                                 "when the PTO damping is 0 (finer dp or a heavier flap lowers it; docs/flaps.md)")
    height = max(cfg.tank.height_m, d + 3 * H)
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
        energy_flux_w_m=float(wt.energy_flux(H, T, d, cfg.sph.rho0_kg_m3, g)),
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
