"""``owsc sweep --backend ray``: the sweep's batches as Ray tasks, their rows back to the one table.

Each batch (the cases of one tank layout that fit ``--max-tanks``, agents.sweep.run_layout_batch)
is one task that asks for one GPU (``--device cuda``) or one CPU, so Ray packs as many batches at
once as the cluster has GPUs (or cores). The driver writes the table after each finished task,
exactly as the local backend after each batch, so a killed sweep resumes the same way: finished
cases are skipped, no row is half-written.

A task whose worker dies (the process killed, the node lost, out of memory) is submitted again, at
most ``MAX_RETRIES`` times, and each retry is printed; after that its cases become rows with
``diverged`` true and the cause. An exception in the sweep's own code is not retried: it is raised.
Ray's own task retries are off so that every retry is the driver's and is reported.

Ray is an optional extra (``pip install -e ".[ray]"``); the local backend never imports it.
"""

from __future__ import annotations

import os
import sys

MAX_RETRIES = 2
# Test hook: a path; the first task that finds no file there creates it and kills its own worker.
CRASH_ONCE_ENV = "OWSC_SWEEP_TEST_CRASH_ONCE"


def _task(batch, group, settings):
    marker = os.environ.get(CRASH_ONCE_ENV)
    if marker:
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)  # atomic: one task only
        except FileExistsError:
            pass
        else:
            os.close(fd)
            os._exit(1)  # as a killed worker: no exception, no result
    from .sweep import run_layout_batch

    return run_layout_batch(batch, group, settings)


def run_on_ray(work, settings: dict, address: str | None = None, log=None):
    """Yields the rows of each (batch, group) of ``work`` as its Ray task finishes (any order)."""
    import ray
    from ray import exceptions as rex

    from .sweep import failed_row

    log = log or (lambda m: print(m, file=sys.stderr))
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    resources = {"num_gpus": 1} if settings["device"] == "cuda" else {"num_cpus": 1}
    task = ray.remote(max_retries=0, **resources)(_task)
    lost = tuple(getattr(rex, n) for n in ("WorkerCrashedError", "NodeDiedError", "OutOfMemoryError",
                                            "TaskUnschedulableError", "ObjectLostError") if hasattr(rex, n))
    pending = {task.remote(batch, group, settings): (i, 0) for i, (batch, group) in enumerate(work)}
    while pending:
        (ref,), _ = ray.wait(list(pending), num_returns=1)
        i, attempt = pending.pop(ref)
        batch, group = work[i]
        try:
            rows = ray.get(ref)
        except lost as e:
            names = ", ".join(c.name for c in batch[:3]) + (", ..." if len(batch) > 3 else "")
            if attempt < MAX_RETRIES:
                log(f"owsc sweep: retry {attempt + 1} of {MAX_RETRIES} for the batch of {names}: "
                    f"its worker was lost ({type(e).__name__})")
                pending[task.remote(batch, group, settings)] = (i, attempt + 1)
                continue
            log(f"owsc sweep: the batch of {names} failed {MAX_RETRIES + 1} times; its rows record why")
            rows = [failed_row(c, f"Ray task lost {MAX_RETRIES + 1} times: {type(e).__name__}") for c in batch]
        yield rows
