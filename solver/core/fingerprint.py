"""A fingerprint of the code that decides a simulation's numbers, for the caches of simulated results.

Wave calibrations (solver.running.calibration) and warm starts (owsc_env.warm_start) are simulated once
and reused by every later run of the same scene. Their keys hash the resolved config, which misses a
change to the scheme itself: a new wall treatment, a fixed kernel, another Warp. The fingerprint closes
that gap. It hashes the source of every module that steps a scene or measures it (PHYSICS_PARTS under
solver/) and the Warp version, so any such change makes the old entries unreachable and they are
simulated again. A changed comment does the same: a recalibration is cheap, a stale one is wrong.
"""

from __future__ import annotations

import functools
import hashlib
from pathlib import Path

# Paths under solver/ whose source decides what a run computes or measures (not how it is driven or saved).
PHYSICS_PARTS = ("core", "scene", "flume", "bodies", "cases", "config.py")


def source_fingerprint(root: Path, parts: tuple[str, ...], extra: str = "") -> str:
    """sha256 (first 16 hex digits) over the .py files of ``parts`` under ``root`` (path and bytes, in path order)."""
    h = hashlib.sha256(extra.encode())
    files = []
    for part in parts:
        p = root / part
        files += sorted(p.rglob("*.py")) if p.is_dir() else [p]
    for f in files:
        h.update(f.relative_to(root).as_posix().encode() + b"\0" + f.read_bytes() + b"\0")
    return h.hexdigest()[:16]


@functools.lru_cache(maxsize=1)
def physics_fingerprint() -> str:
    """The fingerprint of this installation's solver (its PHYSICS_PARTS and the Warp version)."""
    import warp as wp

    return source_fingerprint(Path(__file__).resolve().parents[1], PHYSICS_PARTS, extra=f"warp {wp.config.version}")
