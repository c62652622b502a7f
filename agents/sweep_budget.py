"""``owsc sweep --time-budget-s S``: start no batch that would end past S seconds of the sweep's wall time.

A batch's work is its tanks x particles per tank x the sound-bound steps of its run
(solver.studies.grid_cost.tank_work: the run's simulated time over CFL h / c0, which sets the step of
these scenes), plus, where its layout's wave calibration is neither cached nor made earlier in this sweep,
that calibration's runs of the empty tank, each weighted by the measured ratio of a run alone to a tank in a
batch (grid_cost's reference case): grid_cost's two runs, or one where the cache holds a converged
calibration of a sibling tank (the same empty tank up to its length), made earlier in this sweep or before,
whose factor calibrate() then takes as its first guess (every such calibration of the paper grid so far took
one run; a layout with runs of an unfinished calibration of its own resumes those instead, and may take two). The sweep's rate is its wall seconds so far over the work of the
batches it ran; the next batch starts only if now + its work x that rate stays within the budget. Before
the sweep's first batch the rate is that of the table's rows run on the same card (``table_rate``: a resumed
sweep, e.g. the next device call of gpu_sweep_pieces.sh, knows its batches' cost from the calls before it),
so a batch too long for the whole budget does not start to be cut off by the call's end. With no such rows
(a new sweep, another card) the first batch always starts, so a budget shorter than one batch runs one
batch. A batch that does not fit is left for the next sweep and the sweep goes on to the next that does
(agents.sweep.local_batches).

This is what fills a device call of fixed length with whole batches: a batch stopped by the call's end
would leave a checkpoint behind on a machine that is then given back.
"""

from __future__ import annotations

import json
import math
import time
from dataclasses import dataclass

from solver.running.calibration import TOLERANCE, result_path, sibling_calibration
from solver.studies import grid_cost

_TANK_WORK: dict[str, tuple[int, float]] = {}  # a layout's config (pto left out) -> grid_cost.tank_work of it


def tank_work(cfg) -> tuple[int, float]:
    """grid_cost.tank_work (a scene built, about 0.1 s) once per tank layout: the cases of a layout differ in
    their PTO alone, which changes neither their particles nor their steps."""
    layout = cfg.to_dict()
    layout.pop("pto", None)
    key = json.dumps(layout, sort_keys=True, default=str)
    if key not in _TANK_WORK:
        _TANK_WORK[key] = grid_cost.tank_work(cfg)
    return _TANK_WORK[key]


# Seconds of a calibration run alone per second of one tank in a batch, at equal particles and steps.
CALIBRATION_OVER_BATCHED = grid_cost.REFERENCE_CALIBRATION_RUN_S / grid_cost.REFERENCE_TANK_S


@dataclass(frozen=True)
class BatchWork:
    work: float  # tank particle-steps at the batched rate, its calibration included where it runs one
    calibration_key: str | None  # the layout's calibration (None: not calibrated or too short to be)


class TimeBudget:
    """Decides, batch by batch, whether the next one fits in ``budget_s`` of wall time from its start."""

    def __init__(self, budget_s: float, calibrate: bool, cache_dir=None, start_s: float | None = None,
                 prior_s_per_work: float | None = None):
        """``start_s``: the time.perf_counter() the budget counts from (default now). ``prior_s_per_work``:
        seconds per unit of work before this sweep has run a batch (``table_rate``; None: the first batch
        starts whatever its size)."""
        self.budget_s, self.calibrate, self.cache_dir = float(budget_s), bool(calibrate), cache_dir
        self.start_s = time.perf_counter() if start_s is None else float(start_s)
        self.prior_s_per_work = prior_s_per_work
        self.work_done = 0.0
        self.calibrated: set[str] = set()  # calibration keys made in this sweep

    def estimate(self, batch, group) -> BatchWork:
        """The work of ``batch`` (cases of ``group``, one layout)."""
        particles, steps = tank_work(group[0].cfg)
        work, key = len(batch) * particles * steps, None
        if self.calibrate:
            calibration = grid_cost.calibration_plan(group[0].cfg)
            if calibration is not None:
                key, run_work, upstream = calibration
                # a cached result counts as made (calibrate() may still run again under a stricter tolerance)
                if key not in self.calibrated and not result_path(key, self.cache_dir).is_file():
                    work += self.calibration_runs(upstream) * CALIBRATION_OVER_BATCHED * run_work
        return BatchWork(work, key)

    def calibration_runs(self, upstream: str) -> int:
        """Runs a calibration not yet made should take: one where a sibling's factor is its first guess (the
        cache holds a converged calibration of a sibling tank, as calibrate() looks for one)."""
        sibling = sibling_calibration(upstream, self.cache_dir, TOLERANCE)
        return grid_cost.SIBLING_CALIBRATION_RUNS if sibling else grid_cost.CALIBRATION_RUNS

    def elapsed_s(self) -> float:
        return time.perf_counter() - self.start_s

    def seconds(self, batch: BatchWork) -> float | None:
        """The wall seconds ``batch`` should take at the rate measured so far, else the prior one (None: neither)."""
        if self.work_done > 0:
            return batch.work * self.elapsed_s() / self.work_done
        return None if self.prior_s_per_work is None else batch.work * self.prior_s_per_work

    def fits(self, batch: BatchWork) -> bool:
        """Whether ``batch`` ends within the budget (yes for the first where no rate is known)."""
        seconds = self.seconds(batch)
        return seconds is None or self.elapsed_s() + seconds <= self.budget_s

    def ran(self, batch: BatchWork) -> None:
        """Counts a finished batch (and its layout's calibration as made)."""
        self.work_done += batch.work
        if batch.calibration_key is not None:
            self.calibrated.add(batch.calibration_key)


def table_rate(rows, cases, device: str) -> tuple[float, int] | None:
    """(wall seconds per unit of work, rows used) of a sweep table's healthy ``rows`` run on ``device``'s card,
    or None where there are none. ``cases``: case name -> its Case (the work of a row is that of its case's
    config, as ``TimeBudget.estimate`` counts it); ``device``: a Warp device ("cuda", "cuda:0", "cpu"),
    matched by its card's name against the rows' ``device`` ("cuda:0 (NVIDIA H200)"). A CPU's name is Warp's
    platform.processor() ("x86_64", "CPU"), which does not tell one machine from another: a CPU sweep moved
    between machines takes the first one's rate until it has run a batch."""
    import warp as wp

    card = f"({wp.get_device(device).name})"
    seconds = work = 0.0
    used = 0
    for r in rows:
        case, wall = cases.get(r["case"]), r.get("wall_time_per_tank_s")
        if (case is None or r.get("diverged") or not str(r.get("device") or "").endswith(card)
                or wall is None or not math.isfinite(wall) or wall <= 0):
            continue
        particles, steps = tank_work(case.cfg)
        seconds, work, used = seconds + wall, work + particles * steps, used + 1
    return (seconds / work, used) if used else None
