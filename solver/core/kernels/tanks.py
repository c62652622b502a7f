"""Per-tank bookkeeping on the device: end times, and the index fix-ups of saving or restoring one tank.

A tank's particle slots, cell ranges, bodies and clock row are contiguous blocks of the batch's
arrays; moving a tank from one block to another is a plain copy plus these shifts of the indices
that point into the particle arrays (particle ids and cell ranges).
"""

import warp as wp

from ..constants import CLOCK_T_END


@wp.kernel
def set_end_times(clock: wp.array(dtype=wp.float64, ndim=2), t_end: wp.array(dtype=wp.float64)):
    w = wp.tid()
    clock[w, CLOCK_T_END] = t_end[w]


@wp.kernel
def shift_ids(ids: wp.array(dtype=wp.int32), offset: int, delta: int):
    """ids[offset + i] += delta (particle ids of one tank's block)."""
    i = wp.tid()
    ids[offset + i] = ids[offset + i] + delta


@wp.kernel
def shift_cell_ranges(cell_start: wp.array(dtype=wp.int32), cell_end: wp.array(dtype=wp.int32), offset: int,
                      delta: int):
    """Moves the occupied cell ranges of one tank's block by delta slots (cell_end = 0 marks an empty cell)."""
    c = wp.tid() + offset
    if cell_end[c] > 0:
        cell_start[c] = cell_start[c] + delta
        cell_end[c] = cell_end[c] + delta


@wp.kernel
def clear_failure(fail_info: wp.array(dtype=wp.int32, ndim=2), fail_vals: wp.array(dtype=wp.float64, ndim=2),
                  tank: int):
    k = wp.tid()
    fail_info[tank, k] = 0
    fail_vals[tank, k] = wp.float64(0.0)
