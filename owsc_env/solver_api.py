"""The few Simulator calls the env layer makes on single tanks, in one place.

Today's Simulator has one clock for the whole batch, so only a one-tank Simulator can be reset or
stepped on its own; the per-tank API (save_tank / restore_tank / per-tank advance_to) replaces these
bodies when it lands.
"""

from __future__ import annotations

import numpy as np

from solver.errors import SimulationDiverged


def per_tank_clocks(sim) -> bool:
    return hasattr(sim, "restore_tank")


def _require_one_tank(sim):
    if sim.model.n_tanks != 1:
        raise NotImplementedError("independent tanks need the per-tank Simulator API (per-tank clocks)")


def save_tank(sim, tank: int) -> dict[str, np.ndarray]:
    """Host copy of one tank's state (particles, bodies, clock, PTO damping, paddle signal)."""
    _require_one_tank(sim)
    return sim.save_state()


def device_snapshot(sim, snap: dict[str, np.ndarray]):
    """What :func:`restore_tank` takes, made once per snapshot and Simulator."""
    return snap


def restore_tank(sim, tank: int, snap) -> None:
    _require_one_tank(sim)
    sim.load_state(snap)


def advance(sim, t_end_s: np.ndarray) -> dict[int, SimulationDiverged]:
    """Steps each tank to its own end time (s); returns the tanks that failed, with why."""
    _require_one_tank(sim)
    try:
        sim.advance_to(float(t_end_s[0]))
    except SimulationDiverged as e:
        return {0: e}
    return {}


def tank_times_s(sim) -> np.ndarray:
    return np.array([sim.time_s])


def tank_steps(sim) -> np.ndarray:
    return np.array([sim.steps])
