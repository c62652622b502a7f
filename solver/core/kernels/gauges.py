"""Wave gauges: the fluid colour function C = sum_j V_j W sampled along vertical lines.

The host integrates C over the column, which gives the local water volume per unit length
(depth + surface elevation, smoothed over the kernel support).
"""

import warp as wp

from ..constants import KIND_FLUID
from .common import SphParams, rel_pos, wendland_w


@wp.kernel
def gauge_colour(gauge_x: wp.array(dtype=wp.float64), z_samples: wp.array(dtype=wp.float64), n_gauges: int,
                 grid_origin: wp.array(dtype=wp.vec2d), cell_start: wp.array(dtype=wp.int32),
                 cell_end: wp.array(dtype=wp.int32), pos: wp.array(dtype=wp.vec2d), rho: wp.array(dtype=float),
                 mass: wp.array(dtype=float), kind: wp.array(dtype=wp.int32), p: SphParams,
                 colour: wp.array(dtype=float, ndim=2)):
    """colour[tank * n_gauges + g, iz] at (gauge_x[g], z_samples[iz]) of each tank."""
    row, iz = wp.tid()
    tank = row / n_gauges
    g = row - tank * n_gauges
    o = grid_origin[tank]
    xp = wp.vec2d(gauge_x[g], z_samples[iz])
    cx = int((xp[0] - o[0]) * wp.float64(p.inv_cell))
    cz = int((xp[1] - o[1]) * wp.float64(p.inv_cell))
    c = float(0.0)
    base = tank * p.ncells
    for dz in range(-p.cell_reach, p.cell_reach + 1):
        zz = cz + dz
        if zz < 0 or zz >= p.ncz:
            continue
        for dx in range(-p.cell_reach, p.cell_reach + 1):
            xx = cx + dx
            if xx < 0 or xx >= p.ncx:
                continue
            cell = base + zz * p.ncx + xx
            for j in range(cell_start[cell], cell_end[cell]):
                if kind[j] != KIND_FLUID:
                    continue
                r = rel_pos(xp, pos[j])
                c += mass[j] / rho[j] * wendland_w(wp.dot(r, r), p)
    colour[row, iz] = c
