"""The ``--device`` check of the agents' commands (evaluate, sweep, train, train-many, search, compare).

argparse's choices refuse a name other than cpu and cuda; this refuses ``--device cuda`` on a machine
without CUDA, as ``owsc run`` does (solver.cli.resolve_device), before anything is built or written,
rather than as Warp's traceback from deep inside the first simulator. With ``--backend ray`` the device
is the workers' and is not checked here.
"""

from __future__ import annotations


def check_device(args, parser) -> None:
    """``parser.error`` naming ``--device`` where the device asked for is not on this machine."""
    if getattr(args, "device", None) is None or getattr(args, "backend", "local") == "ray":
        return
    from solver.cli import resolve_device
    from solver.errors import ConfigError

    try:
        resolve_device(args.device)
    except ConfigError as e:
        parser.error(f"argument --device: {e.message}")
