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
def shift_cell_ranges(cell_first: wp.array(dtype=wp.int32), offset: int, delta: int):
    """Moves the cell lists of one tank's block of cells by delta slots (cell_first[offset + c] += delta).

    The entry after the block (the next tank's first cell, or the batch's end n) is not the tank's and
    needs no shift: it is always the slot where the next tank's block begins."""
    c = wp.tid() + offset
    cell_first[c] = cell_first[c] + delta


@wp.kernel
def clear_failure(fail_info: wp.array(dtype=wp.int32, ndim=2), fail_vals: wp.array(dtype=wp.float64, ndim=2),
                  tank: int):
    k = wp.tid()
    fail_info[tank, k] = 0
    fail_vals[tank, k] = wp.float64(0.0)
