"""Build: one config becomes the resolved scene the simulator is made from.

``build_scene(cfg)`` applies the wave scene (a ``case: waves`` config leaves the tank length, dp,
paddle motion and gauges to the flume's sizing), checks the flaps against the flume and lays out
the tank's particles; ``Simulator(build_scene(cfg), device)`` then puts it on a device.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..bodies.flap_theory import CHATTER_LIMIT, chatter_number
from ..bodies.flaps import footprint_half_width
from ..config import Config
from ..core.layout import TankLayout
from ..errors import ConfigError
from ..flume.wave_scene import WaveScene, check_gauges, size_wave_scene
from .tank import build_tank, flap_hinges_m


@dataclass(frozen=True)
class BuiltScene:
    """What a run is made of: the config as resolved, one tank's layout and, for waves, the wave scene."""

    config: Config  # with the wave scene applied (waves: tank length, dp, paddle motion)
    layout: TankLayout
    wave: WaveScene | None  # None unless case: waves


def resolve_wave_scene(cfg: Config) -> tuple[Config, WaveScene]:
    """The flume sized for the configured waves, with the flaps checked against it: (resolved config, scene).

    Warns (``validity_warnings``) where a light flap may chatter or a flap reaches into the damping
    zone; raises ConfigError naming the field where a flap stands in the damping zone or outside
    the tank, or a gauge falls outside it.
    """
    resolved, scene = size_wave_scene(cfg)
    w, f = cfg.waves, cfg.flaps
    if f.count:
        chi = chatter_number(f, scene.dp_m, cfg.sph.coef_h, cfg.sph.cfl, cfg.sph.rho0_kg_m3)
        if chi > CHATTER_LIMIT:
            scene.validity_warnings.append(f"flap chatter number {chi:.2f} > {CHATTER_LIMIT}: this light flap may chatter "
                                           "when the PTO damping is 0 (finer dp or a heavier flap lowers it; docs/flaps.md)")
        flap_hinges_m(resolved, scene)  # a flap outside the tank is named before the gauges placed from it
        damp_start = scene.damping_start_x_m
        for i, xf in enumerate(scene.flaps_x_m):
            zone = f"the damping zone (from {damp_start:.3f} m, waves.damping_length_wavelengths = {w.damping_length_wavelengths:g} L)"
            if xf >= damp_start:  # the fluid round it is relaxed to rest: it would measure the damping
                field = f"flaps.x_m[{i}]" if f.x_m is not None else "flaps.spacing_wavelengths"
                raise ConfigError(field, f"flap {i} at x = {xf:.3f} m stands in {zone}, where the fluid is brought "
                                         "to rest; move it ahead of the zone or shorten the zone")
            if xf + footprint_half_width(f) > damp_start:
                scene.validity_warnings.append(f"flap {i} at x = {xf:.3f} m reaches into {zone}: the waves it meets are "
                                               "damped, so its power is not that of the target wave")
    check_gauges(cfg, scene)
    return resolved, scene


def build_scene(cfg: Config) -> BuiltScene:
    """The resolved config, one tank's layout and the wave scene (None unless ``case: waves``)."""
    wave = None
    if cfg.case == "waves":
        cfg, wave = resolve_wave_scene(cfg)
    return BuiltScene(config=cfg, layout=build_tank(cfg, wave), wave=wave)
