"""``owsc sweep --backend ray``: the sweep's batches as Ray tasks, their rows back to the one table.

Each batch (the cases of one tank layout that fit ``--max-tanks``, agents.sweep.run_layout_batch)
is one task that asks for one GPU (``--device cuda``) or one CPU, so Ray packs as many batches at
once as the cluster has GPUs (or cores). The driver writes the table after each finished task,
exactly as the local backend after each batch, so a killed sweep resumes the same way: finished
cases are skipped, no row is half-written. Lost workers are retried and reported by
agents.ray_tasks; a batch lost too often becomes rows with ``diverged`` true and the cause.

Ray is an optional extra (``pip install -e ".[ray]"``); the local backend never imports it.
"""

from __future__ import annotations

from .ray_tasks import map_tasks


def run_on_ray(work, settings: dict, address: str | None = None, log=None):
    """Yields the rows of each (batch, group) of ``work`` as its Ray task finishes (any order)."""
    from .sweep import failed_row, run_layout_batch

    def describe(i):
        batch = work[i][0]
        return "the batch of " + ", ".join(c.name for c in batch[:3]) + (", ..." if len(batch) > 3 else "")

    def on_lost(i, reason):
        return [failed_row(c, reason) for c in work[i][0]]

    items = [(batch, group, settings) for batch, group in work]
    for _, rows in map_tasks(run_layout_batch, items, settings["device"], describe, on_lost, address,
                             command="owsc sweep", log=log):
        yield rows
