"""Warm starts: the wave field after the transient, simulated once per scene and kept.

A flap scene is run from still water through the paddle's ramp, the travel of the waves to the last
flap and two periods of settling (solver.flume.analysis.arrival_time_s, the rule that starts the power window), then on
through one more wave period, taking a snapshot of the tank at ``phases`` evenly spaced instants.
The snapshots are cached in memory (per process) and on disk as one npz per scene, keyed by a hash
of the resolved config, the device kind, the number of phases, the warm-up time and the solver's code.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from solver.core.fingerprint import physics_fingerprint

FORMAT = "owsc_env.warm_start/3"  # bump when the snapshot layout changes
_MEMORY: dict[str, "WarmStart"] = {}


def warmup_time_s(scene) -> float:
    """Ramp + travel of the waves to the last flap at the group velocity + 2 periods (s)."""
    from solver.flume.analysis import arrival_time_s

    return arrival_time_s(scene, max(scene.flaps_x_m))


def clean_window_s(scene, warm_time_s: float) -> float:
    """Time after ``warm_time_s`` until the waves that the first flap reflects, and the paddle (which
    does not absorb) reflects back, return to that flap (s; 0 if they are already there).

    The first reflection leaves the flap when the wave front arrives (x_f / c_g after the paddle starts)
    and travels flap -> paddle -> flap (2 x_f) at c_g, so it is back at 3 x_f / c_g.
    """
    return max(0.0, 3 * min(scene.flaps_x_m) / scene.group_velocity_m_s - warm_time_s)


def phase_times_s(scene, warm_time_s: float, phases: int) -> np.ndarray:
    """The snapshot instants: ``phases`` evenly spaced over the wave period from the warm-up time (s)."""
    return warm_time_s + np.arange(phases) * scene.period_s / phases


def cache_key(resolved_config, device_kind: str, phases: int, warm_time_s: float) -> str:
    """Hash of the resolved one-tank config, the device kind ("cpu"/"cuda"), the phases, the warm-up and
    the solver's code (solver.core.fingerprint: a changed scheme simulates its warm start again)."""
    cfg = replace(resolved_config, run=replace(resolved_config.run, tanks=1))
    text = json.dumps({"format": FORMAT, "config": cfg.to_dict(), "device": device_kind, "phases": phases,
                       "warmup_s": float(warm_time_s), "code": physics_fingerprint()}, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:24]


@dataclass
class WarmStart:
    """Snapshots of one tank at ``times_s``: host arrays of ``TankSnapshot.to_numpy()``."""

    key: str
    times_s: np.ndarray
    snapshots: list[dict[str, np.ndarray]]


def _write(path: Path, warm: WarmStart) -> None:
    """One npz, written whole or not at all (solver.running.output writes to a temporary name and renames)."""
    from solver.running import output

    arrays = {"times_s": warm.times_s}
    for k, snap in enumerate(warm.snapshots):
        arrays.update({f"{k}/{name}": value for name, value in snap.items()})
    output.write_npz(path, **arrays)


def _read(path: Path, key: str) -> WarmStart:
    with np.load(path) as f:
        times = f["times_s"]
        snaps = [{} for _ in times]
        for name in f.files:
            if name != "times_s":
                k, field = name.split("/", 1)
                snaps[int(k)][field] = f[name]
    return WarmStart(key, times, snaps)


def load_or_make(resolved_config, device_kind: str, phases: int, warm_time_s: float, cache_dir: Path,
                 make_simulator) -> WarmStart:
    """The scene's warm start from memory, else from ``cache_dir``, else simulated with the one-tank
    Simulator that ``make_simulator()`` returns (at t = 0), then stored in both."""
    key = cache_key(resolved_config, device_kind, phases, warm_time_s)
    if key in _MEMORY:
        return _MEMORY[key]
    path = Path(cache_dir) / f"{key}.npz"
    if path.exists():
        warm = _read(path, key)
    else:
        sim = make_simulator()
        times = phase_times_s(sim.scene.wave, warm_time_s, phases)
        snaps = []
        for t in times:
            sim.advance_to(float(t))
            snaps.append(sim.save_tank(0).to_numpy())
        warm = WarmStart(key, times, snaps)
        _write(path, warm)
    _MEMORY[key] = warm
    return warm
