"""Cell-list neighbour search: particles are sorted by cell so that each cell row is contiguous.

Cell size is 2h / R (the kernel support over R = run.cells_per_support), so the neighbours of a
particle lie in the (2R + 1)^2 cells around its own; with particles sorted by cell key (tank, row,
column), each of the 2R + 1 rows is one contiguous index range. Each tank has its own grid (same shape, own origin), keyed after the
previous tank's cells, so tanks never see each other.
"""

import warp as wp

from .common import FAIL_DOMAIN, SphParams, eos_values, report_failure


@wp.kernel
def compute_cell_keys(pos: wp.array(dtype=wp.vec2d), world: wp.array(dtype=wp.int32),
                      pid: wp.array(dtype=wp.int32), grid_origin: wp.array(dtype=wp.vec2d),
                      p: SphParams, keys: wp.array(dtype=wp.int32), perm: wp.array(dtype=wp.int32),
                      fail_info: wp.array(dtype=wp.int32, ndim=2), fail_vals: wp.array(dtype=wp.float64, ndim=2),
                      clock: wp.array(dtype=wp.float64, ndim=2), cell_start: wp.array(dtype=wp.int32),
                      cell_end: wp.array(dtype=wp.int32), n: int):
    """Each slot's cell key (and perm = identity for the sort); also clears the cell ranges, slot i
    the cells i, i + n, ... (find_cell_ranges fills the occupied ones after the sort), which saves
    two memset launches per sort."""
    i = wp.tid()
    c = i
    while c < cell_end.shape[0]:
        cell_start[c] = 0
        cell_end[c] = 0
        c += n
    w = world[pid[i]]
    o = grid_origin[w]
    x = pos[i]
    fx = (x[0] - o[0]) * wp.float64(p.inv_cell)
    fz = (x[1] - o[1]) * wp.float64(p.inv_cell)
    # Non-finite positions compare false everywhere; treat them as out of the grid too.
    inside = fx >= wp.float64(0.0) and fz >= wp.float64(0.0) and fx < wp.float64(p.ncx) and fz < wp.float64(p.ncz)
    cx = int(0)
    cz = int(0)
    if inside:
        cx = int(fx)
        cz = int(fz)
    else:
        report_failure(FAIL_DOMAIN, i, 0.0, x, w, fail_info, fail_vals, pid, clock)
    keys[i] = w * p.ncells + cz * p.ncx + cx
    perm[i] = i


@wp.kernel
def find_cell_ranges(keys: wp.array(dtype=wp.int32), n: int, cell_start: wp.array(dtype=wp.int32),
                     cell_end: wp.array(dtype=wp.int32)):
    """cell_start/cell_end (cleared by compute_cell_keys) get [first, last + 1) of each occupied cell."""
    i = wp.tid()
    k = keys[i]
    if i == 0:
        cell_start[k] = i
    elif keys[i - 1] != k:
        cell_start[k] = i
    if i == n - 1:
        cell_end[k] = i + 1
    elif keys[i + 1] != k:
        cell_end[k] = i + 1


@wp.func
def row_range(key_row: int, cx: int, p: SphParams, cell_start: wp.array(dtype=wp.int32),
              cell_end: wp.array(dtype=wp.int32)) -> wp.vec2i:
    """Index range [start, end) of the cells cx-R .. cx+R of one row (key_row = key of column 0)."""
    lo = wp.max(cx - p.cell_reach, 0)
    hi = wp.min(cx + p.cell_reach, p.ncx - 1)
    s = int(2147483647)
    e = int(0)
    for c in range(lo, hi + 1):
        ce = cell_end[key_row + c]
        if ce > 0:
            s = wp.min(s, cell_start[key_row + c])
            e = wp.max(e, ce)
    if e == 0:
        s = 0
    return wp.vec2i(s, e)


@wp.func
def neighbour_row(c: wp.vec3i, dz: int, p: SphParams, cell_start: wp.array(dtype=wp.int32),
                  cell_end: wp.array(dtype=wp.int32)) -> wp.vec2i:
    """Slot range [start, end) of the 2R + 1 cells of row c[1] + dz around cell c = (tank, row, column);
    empty where that row is outside the tank's grid."""
    cz = c[1] + dz
    if cz < 0 or cz >= p.ncz:
        return wp.vec2i(0, 0)
    return row_range(c[0] * p.ncells + cz * p.ncx, c[2], p, cell_start, cell_end)


@wp.func
def cell_of_key(key: int, p: SphParams) -> wp.vec3i:
    """(tank, row, column) of a cell key."""
    w = key / p.ncells
    local = key - w * p.ncells
    cz = local / p.ncx
    return wp.vec3i(w, cz, local - cz * p.ncx)


# Gathers of each particle array into sorted order: dst[i] = src[perm[i]], with the per-slot EOS values
# the neighbour passes read (so no separate EOS launch), the last step's density-diffusion gradient only
# where the next pass reads it (sph.density_gradient = in_force_pass, or a snapshot's), and the
# previous-step velocity and density only where the integrator keeps them (Verlet; the symplectic
# predictor writes its own start values).
@wp.kernel
def gather_state(perm: wp.array(dtype=wp.int32), p: SphParams, with_previous: int, carry_gradient: int,
                 pos: wp.array(dtype=wp.vec2d), vel: wp.array(dtype=wp.vec2), rho: wp.array(dtype=float),
                 vel0: wp.array(dtype=wp.vec2), rho0: wp.array(dtype=float),
                 pid: wp.array(dtype=wp.int32), kind: wp.array(dtype=wp.int32), mass: wp.array(dtype=float),
                 o_pos: wp.array(dtype=wp.vec2d), o_vel: wp.array(dtype=wp.vec2), o_rho: wp.array(dtype=float),
                 o_vel0: wp.array(dtype=wp.vec2), o_rho0: wp.array(dtype=float),
                 o_pid: wp.array(dtype=wp.int32), o_kind: wp.array(dtype=wp.int32),
                 o_mass: wp.array(dtype=float), eos: wp.array(dtype=wp.vec4),
                 grad_rho: wp.array(dtype=wp.vec2), o_grad_rho: wp.array(dtype=wp.vec2)):
    i = wp.tid()
    j = perm[i]
    o_pos[i] = pos[j]
    o_vel[i] = vel[j]
    r = rho[j]
    o_rho[i] = r
    if with_previous != 0:
        o_vel0[i] = vel0[j]
        o_rho0[i] = rho0[j]
    o_pid[i] = pid[j]
    o_kind[i] = kind[j]
    m = mass[j]
    o_mass[i] = m
    if carry_gradient != 0:
        o_grad_rho[i] = grad_rho[j]
    eos_values(i, r, m, p, eos)
