"""Launching the neighbour passes over the particles: one launch on CUDA, a split launch on the CPU.

A Warp kernel launched on the CPU runs its threads one after the other on the calling thread, so a
step used one core however many the machine has. The neighbour passes (the density gradient, the
wall pressure and the force pass: about 90 % of a CPU step) are gathers: each thread writes only its
own particle's results. Their particle range can therefore be split into contiguous chunks launched
from a pool of Python threads at once (Warp's CPU launch calls the compiled kernel through ctypes,
which releases the GIL). The one shared write, the force pass's time-step maxima, goes to slots of
the chunk's own (REDUCE_SLOTS is split between the chunks), and a maximum does not depend on the
order it is taken in, so the results are bit for bit those of one launch, whatever the thread count.
"""

from __future__ import annotations

import os
from concurrent.futures import ThreadPoolExecutor

import warp as wp

from .kernels.common import REDUCE_SLOTS

# Below this many particles a chunk costs more in launch overhead than it saves (a few tens of
# microseconds a launch against a pass of about 1 microsecond a particle on one core).
MIN_PARTICLES_PER_CHUNK = 2048


def available_cores() -> int:
    """The cores this process may run on (its CPU affinity, where the platform tells it)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


def resolve_cpu_threads(requested: int) -> int:
    """run.cpu_threads: 0 = every available core; else as given (at most REDUCE_SLOTS, so each chunk keeps a slot)."""
    return max(1, min(REDUCE_SLOTS, requested if requested > 0 else available_cores()))


class ParticleLauncher:
    """Launches a pass over n particles as ``kernel(first, [slot_base, slot_count,] *inputs)`` on
    chunks [first, first + count): the whole range on CUDA (one launch of ``block_dim`` threads a
    block, graph-capturable), up to ``threads`` chunks on the CPU. A kernel that takes the slot arguments writes its per-tank maxima
    to slots slot_base + (i - first) % slot_count of its tank."""

    def __init__(self, device, n: int, threads: int, block_dim: int):
        chunks = 1
        if device.is_cpu:
            chunks = max(1, min(threads, n // MIN_PARTICLES_PER_CHUNK))
        bounds = [n * k // chunks for k in range(chunks + 1)]
        slot_count = REDUCE_SLOTS // chunks
        self.device, self.block_dim = device, block_dim
        self.chunks = [(bounds[k], bounds[k + 1] - bounds[k], k * slot_count, slot_count) for k in range(chunks)]
        self._pool = None
        self._pool_pid = None

    @property
    def threads(self) -> int:
        return len(self.chunks)

    def launch(self, kernel, inputs: list, with_slots: bool = False) -> None:
        def one(chunk):
            first, count, slot_base, slot_count = chunk
            head = [first, slot_base, slot_count] if with_slots else [first]
            wp.launch(kernel, count, inputs=head + inputs, device=self.device, block_dim=self.block_dim)

        if len(self.chunks) == 1:
            one(self.chunks[0])
            return
        if self._pool_pid != os.getpid():  # first use, or a forked child: the parent's workers are not here
            self._pool = ThreadPoolExecutor(max_workers=len(self.chunks) - 1, thread_name_prefix="owsc-cpu")
            self._pool_pid = os.getpid()
        pending = [self._pool.submit(one, c) for c in self.chunks[1:]]
        one(self.chunks[0])
        for f in pending:
            f.result()  # re-raises a chunk's error here
