"""The ``--device`` check of the agents' commands (evaluate, sweep, train, train-many, search, compare).

argparse's choices refuse a name other than cpu and cuda; this refuses ``--device cuda`` on a machine
without CUDA, as ``owsc run`` does (solver.cli.resolve_device), before anything is built or written,
rather than as Warp's traceback from deep inside the first simulator. sweep and train-many with
``--backend ray`` build nothing on the device here: theirs is the workers', not checked here; evaluate
builds its env on this machine first, Ray or not, so it is checked.
"""

from __future__ import annotations


def check_device(args, parser, ray_workers_only: bool = False) -> None:
    """``parser.error`` naming ``--device`` where the device asked for is not on this machine.
    ``ray_workers_only``: with ``--backend ray`` only the workers use the device (no check here)."""
    if getattr(args, "device", None) is None:
        return
    if ray_workers_only and getattr(args, "backend", "local") == "ray":
        return
    from solver.cli import resolve_device
    from solver.errors import ConfigError

    try:
        resolve_device(args.device)
    except ConfigError as e:
        parser.error(f"argument --device: {e.message}")
