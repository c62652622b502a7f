"""Work items as Ray tasks, one GPU (or one CPU) each, with the driver's own retries of lost workers.

Used by ``owsc sweep --backend ray`` (a task per batch of cases), ``owsc evaluate --backend ray`` (a
task per episode) and ``owsc train-many --backend ray`` (a task per training run). A task whose
worker dies (the process killed, the node lost, out of memory) is submitted again, at most
``MAX_RETRIES`` times, and each retry is printed; after that the item is given to ``on_lost``, which
turns it into a result that records why. An exception in the task's own code is not retried: it is
raised. Ray's own task retries are off so that every retry is the driver's and is reported.

Ray is an optional extra (``pip install -e ".[ray]"``): this module imports it only inside
``map_tasks``, so the commands' ``--backend`` / ``--address`` arguments (``add_backend_arguments``,
``check_backend_arguments``) cost nothing without it.
"""

from __future__ import annotations

import os
import sys

MAX_RETRIES = 2
# Test hook: a path; the first task that finds no file there creates it and kills its own worker.
CRASH_ONCE_ENV = "OWSC_SWEEP_TEST_CRASH_ONCE"


def add_backend_arguments(parser, ray_help: str) -> None:
    """--backend local|ray (``ray_help``: what one task is) and --address, the same in every command."""
    parser.add_argument("--backend", choices=("local", "ray"), default="local", help=ray_help)
    parser.add_argument("--address", default=None,
                        help="ray: the cluster to join (default: start a local one; 'auto': RAY_ADDRESS)")


def check_backend_arguments(args, parser) -> None:
    """Bad --address / --backend input ends in parser.error, naming the argument, before any work."""
    import importlib.util

    if args.address is not None and args.backend != "ray":
        parser.error("argument --address: only with --backend ray")
    if args.backend == "ray" and importlib.util.find_spec("ray") is None:
        parser.error("argument --backend: ray is not installed (pip install -e '.[ray]')")


def _crash_once_for_tests():
    marker = os.environ.get(CRASH_ONCE_ENV)
    if marker:
        try:
            fd = os.open(marker, os.O_CREAT | os.O_EXCL | os.O_WRONLY)  # atomic: one task only
        except FileExistsError:
            return
        os.close(fd)
        os._exit(1)  # as a killed worker: no exception, no result


def _run(fn, args):
    _crash_once_for_tests()
    return fn(*args)


def map_tasks(fn, items: list[tuple], device: str, describe, on_lost, address: str | None = None,
              command: str = "owsc", log=None):
    """Yields (index, fn(*items[index])) as each Ray task finishes (any order); ``fn`` must be importable
    by the workers (a module-level function). ``device`` "cuda" asks one GPU per task, else one CPU.
    ``describe(index)`` names an item in the retry messages; ``on_lost(index, reason)`` is the result of
    an item whose worker was lost MAX_RETRIES + 1 times."""
    import ray
    from ray import exceptions as rex

    log = log or (lambda m: print(m, file=sys.stderr))
    if not ray.is_initialized():
        ray.init(address=address, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    resources = {"num_gpus": 1} if device == "cuda" else {"num_cpus": 1}
    task = ray.remote(max_retries=0, **resources)(_run)
    lost = tuple(getattr(rex, n) for n in ("WorkerCrashedError", "NodeDiedError", "OutOfMemoryError",
                                            "TaskUnschedulableError", "ObjectLostError") if hasattr(rex, n))
    pending = {task.remote(fn, args): (i, 0) for i, args in enumerate(items)}
    while pending:
        (ref,), _ = ray.wait(list(pending), num_returns=1)
        i, attempt = pending.pop(ref)
        try:
            result = ray.get(ref)
        except lost as e:
            if attempt < MAX_RETRIES:
                log(f"{command}: retry {attempt + 1} of {MAX_RETRIES} for {describe(i)}: "
                    f"its worker was lost ({type(e).__name__})")
                pending[task.remote(fn, items[i])] = (i, attempt + 1)
                continue
            log(f"{command}: {describe(i)} failed {MAX_RETRIES + 1} times; its result records why")
            result = on_lost(i, f"Ray task lost {MAX_RETRIES + 1} times: {type(e).__name__}")
        yield i, result
