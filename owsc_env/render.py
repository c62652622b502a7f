"""rgb_array frames of one tank, rasterised with numpy alone (no matplotlib).

Fluid particles are coloured by speed (dark blue at rest to yellow at ``speed_scale_m_s`` and
above), fixed walls grey, the paddle dark grey, flap particles red; gauges are yellow vertical lines.
Wave tanks are long and shallow, so the vertical is stretched until the frame is at least a quarter
as tall as it is wide (the factor is returned beside the frame).
"""

from __future__ import annotations

import numpy as np

from solver.core.constants import KIND_EXCLUDED, KIND_FLUID, KIND_HINGED, KIND_MOVING, KIND_WALL

_RAMP = np.array([[68, 1, 84], [59, 82, 139], [33, 145, 140], [94, 201, 98], [253, 231, 37]], float)  # viridis stops
_KIND_RGB = {KIND_WALL: (150, 150, 150), KIND_MOVING: (70, 70, 70), KIND_HINGED: (220, 40, 40),
             KIND_EXCLUDED: (200, 0, 200)}  # excluded fluid (checks.max_excluded_fraction): magenta, where it froze
_BACKGROUND = (255, 255, 255)
_GAUGE_RGB = (230, 180, 0)


def speed_colours(speed: np.ndarray, scale: float) -> np.ndarray:
    u = np.clip(speed / scale, 0.0, 1.0) * (len(_RAMP) - 1)
    i = np.minimum(u.astype(int), len(_RAMP) - 2)
    f = (u - i)[:, None]
    return ((1 - f) * _RAMP[i] + f * _RAMP[i + 1]).astype(np.uint8)


def rasterise(pos_m: np.ndarray, vel_m_s: np.ndarray, kind: np.ndarray, box_m: tuple[float, float, float, float],
              dp_m: float, speed_scale_m_s: float, gauges_x_m=(), width_px: int = 800) -> tuple[np.ndarray, float]:
    """(frame (height, width, 3) uint8, vertical exaggeration) of particles inside box (x0, z0, x1, z1) m."""
    x0, z0, x1, z1 = box_m
    sx = width_px / (x1 - x0)
    stretch = max(1.0, 0.25 * width_px / ((z1 - z0) * sx))
    sz = sx * stretch
    height_px = int(np.ceil((z1 - z0) * sz))
    frame = np.empty((height_px, width_px, 3), np.uint8)
    frame[:] = _BACKGROUND
    colours = np.empty((len(kind), 3), np.uint8)
    fluid = kind == KIND_FLUID
    colours[fluid] = speed_colours(np.linalg.norm(vel_m_s[fluid], axis=1), speed_scale_m_s)
    for k, rgb in _KIND_RGB.items():
        colours[kind == k] = rgb
    # Each particle fills its dp x dp square (at least one pixel), so the water reads as a continuum.
    rx, rz = int(np.ceil(0.5 * dp_m * sx)), int(np.ceil(0.5 * dp_m * sz))
    col = np.clip(((pos_m[:, 0] - x0) * sx).astype(int), 0, width_px - 1)
    row = np.clip(height_px - 1 - ((pos_m[:, 1] - z0) * sz).astype(int), 0, height_px - 1)
    for dr in range(-rz, rz + 1):
        for dc in range(-rx, rx + 1):
            frame[np.clip(row + dr, 0, height_px - 1), np.clip(col + dc, 0, width_px - 1)] = colours
    for xg in gauges_x_m:
        c = int((xg - x0) * sx)
        if 0 <= c < width_px:
            frame[:, c] = _GAUGE_RGB
    return frame, stretch
