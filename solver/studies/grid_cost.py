"""What a case grid would cost on one GPU, projected from one measured case.

    python benchmarks/grid_cost.py configs/paper/grid.yaml [--cfl 0.4] [--set KEY=VALUE ...] [--out TABLE.csv]
        [--table SWEEP/results.parquet [--cache-dir CACHE]]

Each batch of the grid (the cases that differ only in their damping, as ``owsc sweep`` groups them) is
laid out without being stepped, for its particles per tank. Its steps are the measured case's, scaled by
its simulated time over the sound bound of its time step, CFL h / c0, which sets the step of these scenes
(the measured case's steps over that bound give the factor that the force and viscous bounds add). A tank's
seconds in a batch then go with particles x steps at the measured case's rate. Each batch adds its
calibration, ``--calibration-runs`` runs of its empty tank (the particles of that tank, without flaps) alone
at the measured calibration's rate, once for the batches whose empty tank has the same calibration cache key
(solver.running.calibration.cache_key: the four shapes of a layout share one); ``None`` where the runs are
too short to calibrate. A calibration whose sibling tank (the same empty tank up to its length: the dual
layouts of a condition after its single one) comes earlier in the grid starts from that sibling's factor
and is counted as ``--sibling-calibration-runs`` runs (default 1: the guess lands within tolerance at once,
as it did in all 18 such calibrations of WC1-6's dual layouts, at -0.18 to -1.44 % of H, against two runs
for each of the 8 made without a sibling; benchmarks/RESULTS.md, sessions 50, 53 and 54).

The defaults are the measured WC4 case (benchmarks/RESULTS.md, "The WC4 single-flap sweep at H/dp 15"):
rectangular single flap, H/dp 15, DBC walls, one H100: 81,081 particles, 106,970 steps, 25.28 s a tank in
the batch of six dampings (its steps are those of the knob map's sealed DBC single run of that case), and
44.5 s a calibration run, taken with extrapolated walls, so an upper bound for DBC (the walls then stood
3 H above the still water; at 4 H the same tank has 81,231 particles). The projection is no measurement: it
assumes every case steps at that case's rate per particle-step, which larger batches and tanks beat and
smaller ones miss.

``--table`` reads an ``owsc sweep`` table of the grid: its cases are done, their measured GPU seconds
(``wall_time_per_tank_s``, calibrations not included) set beside this projection of the same cases, and the
rest is projected as left, in projected hours and at the measured over projected ratio, the cases apart from
the calibrations left (the grid's cases: the measured and, at that ratio, those left): where a grid run in
pieces stands. Where the table's cases ran on more than one card (its ``device`` column), the ratio is also
given card by card; where its rows have ``steps_per_tank``, each batch's line sets their mean beside the estimated
steps and splits the batch's ratio into its steps' share and the time a step ("a step": the time ratio over the
steps ratio, where none of the batch's tanks diverged). With ``--cache-dir`` (the sweep's calibration cache, as
``owsc sweep --cache-dir``), the calibrations it holds are not counted as left, as the sweep's time budget
counts them, and the layouts whose calibration is still to make are named.
"""

from __future__ import annotations

import argparse
import math
import re
import sys
from collections import OrderedDict
from pathlib import Path

from ..config import load_config
from ..core.constants import smoothing_length, sound_speed_m_s
from ..errors import ConfigError
from ..running import output
from ..running.calibration import (cache_folder, cache_key, empty_tank_config, is_calibration_file, result_path,
                                   upstream_key)
from ..running.grid import GridRun, expand_grid
from ..scene.build import build_scene

REFERENCE_CASE = "configs/paper/wc4.yaml", ("flaps.count=1", "flaps.shape=rectangular", "pto.damping=20")
REFERENCE_PARTICLES = 81_081
REFERENCE_STEPS = 106_970
REFERENCE_TANK_S = 25.28  # GPU seconds a tank, six tanks in one batch (H100)
REFERENCE_CALIBRATION_RUN_S = 44.5  # GPU seconds of one empty-tank run, alone (H100)
CALIBRATION_RUNS = 2  # runs a layout's calibration takes: two in every measured case (RESULTS.md, the WC4 sweeps)
SIBLING_CALIBRATION_RUNS = 1  # runs where a sibling tank's factor is the first guess (13 of 13 in the paper grid so far)


def sound_bound_steps(cfg, cfl: float | None = None) -> float:
    """Simulated time over the time step's sound bound CFL h / c0 of a resolved config."""
    s = cfg.sph
    dt = (cfl or s.cfl) * smoothing_length(s.dp, s.coef_h) / sound_speed_m_s(s.coef_sound, s.gravity_m_s2,
                                                                              cfg.tank.water_depth_m)
    return cfg.run.duration_s / dt


def batch_key(run: GridRun) -> tuple:
    """The cases ``owsc sweep`` puts in one batch share everything but their PTO damping."""
    return run.config_path, tuple(o for o in run.overrides if not o.startswith("pto.damping="))


def tank_work(cfg, cfl: float | None = None) -> tuple[int, float]:
    """(particles per tank, sound-bound steps) of one config, laid out and not stepped."""
    scene = build_scene(cfg)
    return len(scene.layout.kind), sound_bound_steps(scene.config, cfl)


def calibration_work(cfg, cfl: float | None = None) -> tuple[str, float] | None:
    """(calibration cache key, particles x sound-bound steps of one run of the empty tank) of a case, or
    None where its runs are too short to calibrate."""
    calibration = calibration_plan(cfg, cfl)
    return calibration[:2] if calibration else None


def calibration_plan(cfg, cfl: float | None = None) -> tuple[str, float, str] | None:
    """calibration_work's pair and the key the case's calibration shares with its sibling tanks
    (calibration.upstream_key), from one empty tank; None where the runs are too short to calibrate."""
    try:
        empty = empty_tank_config(cfg)
    except ConfigError:
        return None
    particles, steps = tank_work(empty, cfl)
    return cache_key(empty), particles * steps, upstream_key(empty)


def grid_batches(grid: str) -> OrderedDict[tuple, list[GridRun]]:
    """The grid's cases grouped as ``owsc sweep`` batches them (batch_key), in the grid's order: ``project``'s rows."""
    batches: OrderedDict[tuple, list[GridRun]] = OrderedDict()
    for run in expand_grid(grid):
        batches.setdefault(batch_key(run), []).append(run)
    return batches


def project(grid: str, cfl: float | None = None, calibration_runs: int = CALIBRATION_RUNS, reference=REFERENCE_CASE,
            reference_particles: int = REFERENCE_PARTICLES, reference_steps: int = REFERENCE_STEPS,
            reference_tank_s: float = REFERENCE_TANK_S,
            reference_calibration_run_s: float = REFERENCE_CALIBRATION_RUN_S, overrides=(),
            done: dict[str, float] | None = None, sibling_calibration_runs: int = SIBLING_CALIBRATION_RUNS,
            batches: OrderedDict[tuple, list[GridRun]] | None = None, cache_dir=None) -> list[dict]:
    """One row per batch of ``grid``: its cases, particles, estimated steps and GPU seconds; ``overrides``
    (KEY=VALUE, as ``owsc sweep --set``) on top of every case. With ``done`` (case name -> measured GPU
    seconds a tank, a sweep table's ``wall_time_per_tank_s``), each row also has ``cases_done``,
    ``done_gpu_s`` (measured), ``done_projected_gpu_s`` (this projection of the same cases), ``left_gpu_s``
    (the projection of its other cases, ``left_cases_gpu_s``, and of its calibration, ``left_calibration_gpu_s``,
    unless a done case shares that calibration or ``cache_dir``, a calibration cache as ``owsc sweep
    --cache-dir``'s, holds it) and ``calibration_left`` (whether that calibration is counted there);
    ``calibration_cached``: whether ``cache_dir`` holds it.
    ``batches``: ``grid_batches(grid)`` where the caller has it already (the rows follow its order)."""
    ref_cfg = build_scene(load_config(reference[0], list(reference[1]))).config
    step_factor = reference_steps / sound_bound_steps(ref_cfg)
    per_particle_step = reference_tank_s / (reference_particles * reference_steps)
    calibration_per_particle_step = reference_calibration_run_s / (reference_particles * reference_steps)
    batches = grid_batches(grid) if batches is None else batches
    laid_out = []  # per batch: its runs, particles, steps, calibration (key, work) or None
    for key, runs in batches.items():
        cfg = load_config(key[0], list(key[1]) + list(overrides))
        particles, bound_steps = tank_work(cfg, cfl)
        laid_out.append((runs, particles, step_factor * bound_steps, calibration_plan(cfg, cfl) if calibration_runs else None))
    made = {c[0] for runs, _, _, c in laid_out if c is not None and done and any(r.name in done for r in runs)}
    # a cached calibration counts as made, as owsc sweep's time budget counts it
    cached = set() if cache_dir is None else {c[0] for *_, c in laid_out
                                              if c is not None and result_path(c[0], cache_dir).is_file()}
    made |= cached
    rows, calibrated, siblings = [], set(), set()
    for runs, particles, steps, calibration in laid_out:
        tank_s = particles * steps * per_particle_step
        if calibration is None:
            calibration_s = None if calibration_runs else 0.0
        elif calibration[0] in calibrated:
            calibration_s = 0.0
        else:
            calibrated.add(calibration[0])
            n_runs = min(calibration_runs, sibling_calibration_runs) if calibration[2] in siblings else calibration_runs
            siblings.add(calibration[2])
            calibration_s = n_runs * calibration[1] * step_factor * calibration_per_particle_step
        row = {"batch": re.sub(r"_damping-[^_]+", "", runs[0].name), "cases": len(runs), "particles_per_tank": particles,
               "steps_estimated": round(steps), "tank_gpu_s": tank_s, "cases_gpu_s": len(runs) * tank_s,
               "calibration_gpu_s": calibration_s, "calibration_cached": calibration is not None and calibration[0] in cached}
        if done is not None:
            finished = [r.name for r in runs if r.name in done]
            pending_calibration = calibration_s if calibration is None or calibration[0] not in made else 0.0
            left_cases, left_calibration = (len(runs) - len(finished)) * tank_s, pending_calibration or 0.0
            row.update({"cases_done": len(finished), "done_gpu_s": sum(done[n] for n in finished),
                        "done_projected_gpu_s": len(finished) * tank_s, "left_cases_gpu_s": left_cases,
                        "left_calibration_gpu_s": left_calibration, "left_gpu_s": left_cases + left_calibration,
                        "calibration_left": bool(pending_calibration)})
        rows.append(row)
    return rows


def _read_sweep_table(path):
    """An ``owsc sweep`` table, results.parquet or results.csv, as a pyarrow Table."""
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    path = Path(path)
    return pacsv.read_csv(path) if path.suffix == ".csv" else pq.read_table(path)


def table_times(path) -> dict[str, float]:
    """Case name -> ``wall_time_per_tank_s`` of an ``owsc sweep`` table (Parquet or CSV), healthy rows or not."""
    rows = _read_sweep_table(path).select(["case", "wall_time_per_tank_s"]).to_pylist()
    return {r["case"]: r["wall_time_per_tank_s"] for r in rows
            if r["wall_time_per_tank_s"] is not None and math.isfinite(r["wall_time_per_tank_s"])}


def _table_column(path, column: str) -> dict:
    """Case name -> ``column`` of an ``owsc sweep`` table, the rows where it is set (none where the table was
    written before the column)."""
    table = _read_sweep_table(path)
    if column not in table.column_names:
        return {}
    return {r["case"]: r[column] for r in table.select(["case", column]).to_pylist() if r[column] is not None}


def table_steps(path) -> dict[str, int]:
    """Case name -> ``steps_per_tank`` of an ``owsc sweep`` table."""
    return _table_column(path, "steps_per_tank")


def table_devices(path) -> dict[str, str]:
    """Case name -> ``device`` of an ``owsc sweep`` table (empty where the table has no ``device`` column)."""
    return {case: device for case, device in _table_column(path, "device").items() if device}


def table_diverged(path) -> list[str]:
    """The cases whose rows in an ``owsc sweep`` table diverged (none where the table has no ``diverged`` column)."""
    return [case for case, diverged in _table_column(path, "diverged").items() if diverged]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("grid", help="grid YAML file (e.g. configs/paper/grid.yaml)")
    ap.add_argument("--cfl", type=float, default=None, help="project the grid at this sph.cfl (default: each config's)")
    ap.add_argument("--calibration-runs", type=int, default=CALIBRATION_RUNS,
                    help=f"empty-tank runs a batch's calibration takes (default {CALIBRATION_RUNS})")
    ap.add_argument("--sibling-calibration-runs", type=int, default=SIBLING_CALIBRATION_RUNS,
                    help=f"runs of a calibration whose sibling tank is calibrated before it (default {SIBLING_CALIBRATION_RUNS})")
    ap.add_argument("--calibrated", action="store_true", help="the calibrations are cached: count none")
    ap.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                    help="config override on top of every case, as owsc sweep --set (repeatable)")
    ap.add_argument("--table", default=None, help="an owsc sweep table of this grid (results.parquet or .csv): "
                                                  "its cases' measured GPU time against the projection, and what is left")
    ap.add_argument("--cache-dir", default=None,
                    help="with --table: the sweep's calibration cache (as owsc sweep --cache-dir): the calibrations "
                         "it holds are not counted as left, and those still to make are named")
    ap.add_argument("--out", default=None, help="also write the rows to this CSV file")
    a = ap.parse_args(argv)
    if a.cfl is not None and not (math.isfinite(a.cfl) and a.cfl > 0):
        ap.error(f"argument --cfl: must be a number above 0, got {a.cfl:g}")
    if a.calibration_runs < 0:
        ap.error(f"argument --calibration-runs: must be 0 or more, got {a.calibration_runs}")
    if a.sibling_calibration_runs < 1:
        ap.error(f"argument --sibling-calibration-runs: must be 1 or more, got {a.sibling_calibration_runs}")
    if not Path(a.grid).is_file():
        ap.error(f"grid file {a.grid} does not exist")
    done = None
    if a.table is not None:
        if not Path(a.table).is_file():
            ap.error(f"argument --table: no such file {a.table}")
        try:
            done = table_times(a.table)
        except (KeyError, ValueError, OSError) as e:  # not a sweep table
            ap.error(f"argument --table: {a.table} is not an owsc sweep table ({e})")
    if a.cache_dir is not None:
        if a.table is None:
            ap.error("argument --cache-dir: needs --table (it changes only what is left)")
        if not Path(a.cache_dir).is_dir():
            ap.error(f"argument --cache-dir: no such folder {a.cache_dir}")
        if not cache_folder(a.cache_dir).is_dir() and any(map(is_calibration_file, Path(a.cache_dir).glob("*.json"))):
            # the calibrations are kept in CACHE/calibration/KEY.json: this folder is most likely CACHE/calibration
            ap.error(f"argument --cache-dir: {a.cache_dir} holds calibrations (KEY.json) but no calibration/ folder: "
                     f"it is the calibrations' own folder; the cache is the one above it, "
                     f"{Path(a.cache_dir).resolve().parent} (as owsc sweep --cache-dir)")
    try:
        batches = grid_batches(a.grid)  # laid out once: project's rows follow it, one a batch
        rows = project(a.grid, a.cfl, 0 if a.calibrated else a.calibration_runs, overrides=a.overrides, done=done,
                       sibling_calibration_runs=a.sibling_calibration_runs, batches=batches, cache_dir=a.cache_dir)
    except ValueError as e:  # solver.ConfigError of a bad --set
        ap.error(str(e))
    diverged = table_diverged(a.table) if done is not None else []  # read once: each batch's line and the summary
    steps = table_steps(a.table) if done is not None else {}
    for r, runs in zip(rows, batches.values(), strict=True):
        measured = ""
        if r.get("cases_done"):  # the table's own time a tank for this batch (diverged tanks too), against the projection
            tank = r["done_gpu_s"] / r["cases_done"]
            time_ratio = tank / r["tank_gpu_s"]
            stopped = sum(run.name in diverged for run in runs)
            measured = (f"  measured {tank:6.2f} s ({time_ratio:.3f}), {r['cases_done']} done"
                        + (f", {stopped} diverged" if stopped else ""))
            # the steps the healthy tanks took against the estimate (the adaptive step's share of a ratio); a
            # diverged tank's count stops at its divergence, its time a tank does not
            counted = [steps[run.name] for run in runs if run.name in steps and run.name not in diverged]
            if counted:
                mean = sum(counted) / len(counted)
                steps_ratio = mean / r["steps_estimated"]
                measured += f", {mean:,.0f} steps ({steps_ratio:.3f})"
                if not stopped:  # the time a step against the projection's
                    measured += f", a step {time_ratio / steps_ratio:.3f}"
        print(f"{r['batch']:<52} {r['cases']:3d} cases  {r['particles_per_tank']:8,d} particles  "
              f"{r['steps_estimated']:8,d} steps  {r['tank_gpu_s']:6.1f} s a tank{measured}")
    cases = sum(r["cases_gpu_s"] for r in rows) / 3600
    calib = sum(r["calibration_gpu_s"] or 0.0 for r in rows) / 3600
    uncalibrated = sum(r["calibration_gpu_s"] is None for r in rows)
    n = sum(r["cases"] for r in rows)
    print(f"{n} cases in {len(rows)} batches: {cases:.2f} GPU-hours of cases + {calib:.2f} of calibration = "
          f"{cases + calib:.2f} GPU-hours (projected from the H100 case in this module's docstring)")
    if uncalibrated:
        print(f"{uncalibrated} batches' runs are too short to calibrate (run.duration_s): no calibration counted for them")
    if done is not None:
        n_done = sum(r["cases_done"] for r in rows)
        measured, projected = sum(r["done_gpu_s"] for r in rows), sum(r["done_projected_gpu_s"] for r in rows)
        tank_s = {run.name: row["tank_gpu_s"] for row, runs in zip(rows, batches.values(), strict=True) for run in runs}
        unknown = len(set(done) - set(tank_s))
        left = sum(r["left_cases_gpu_s"] for r in rows) / 3600
        left_calibrations = [r["left_calibration_gpu_s"] for r in rows if r["calibration_left"]]
        ratio = measured / projected if projected > 0 else float("nan")
        # the cases apart from the calibrations, as the measured time has them: the grid's cases are the measured
        # and, at the measured ratio, the projection of those left
        print(f"{a.table}: {n_done} of {n} cases done in {measured / 3600:.2f} GPU-hours measured (their batches' wall "
              f"time, calibrations not included), {projected / 3600:.2f} projected: measured / projected = {ratio:.3f}; "
              f"left: {n - n_done} cases, {left:.2f} GPU-hours projected"
              + (f", {left * ratio:.2f} at the measured ratio, so {measured / 3600 + left * ratio:.2f} GPU-hours of "
                 "cases for the grid" if math.isfinite(ratio) else "")
              + (f"; and {len(left_calibrations)} calibration{'s' if len(left_calibrations) > 1 else ''}, "
                 f"{sum(left_calibrations) / 3600:.2f} GPU-hours projected" if left_calibrations
                 else "; no calibration left")
              + (f"; {unknown} cases of the table are not in this grid" if unknown else ""))
        devices = table_devices(a.table)
        if len(set(devices.values())) > 1:  # one ratio over several cards would mix their speeds
            for device in sorted(set(devices.values())):
                on_card = [n for n in done if devices.get(n) == device and n in tank_s]
                m, p = sum(done[n] for n in on_card), sum(tank_s[n] for n in on_card)
                print(f"  on {device}: {len(on_card)} cases, {m / 3600:.2f} GPU-hours measured, "
                      f"{p / 3600:.2f} projected: measured / projected = {m / p if p > 0 else float('nan'):.3f}")
        if a.cache_dir is not None:
            to_make = [r["batch"] for r in rows if r["calibration_left"]]
            print(f"calibrations still to make for the cases left, by {a.cache_dir}: {len(to_make)}"
                  + (" (" + ", ".join(to_make[:6]) + (", ..." if len(to_make) > 6 else "") + ")" if to_make else ""))
        if diverged:
            print(f"{len(diverged)} of the {n_done} done diverged (owsc sweep --retry-diverged runs them again): "
                  + ", ".join(diverged[:6]) + (", ..." if len(diverged) > 6 else ""))
    if a.out:
        output.write_csv(Path(a.out), rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
