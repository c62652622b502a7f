"""``owsc sweep``: the cases of a grid file run through the env, those that differ only in their PTO damping
as the tanks of one OWSCVectorEnv, into one table.

    owsc sweep GRID [--only PATTERN ...] [--out DIR] [--device cpu|cuda] [--max-tanks N] [--calibrate]
               [--backend local|ray] [--address ADDRESS] [--control-interval-s S] [--set K=V ...]
               [--checkpoint-every-s S] [--time-budget-s S] [--retry-diverged] [--cache-dir DIR] [--no-progress]

Cases: the runs of GRID (solver.running.grid.expand_grid), with ``--set`` on top of each; ``--only`` keeps
the cases whose name matches any of the fnmatch patterns (a pattern matching nothing is an error). Cases
whose resolved configs are equal apart from ``pto.damping`` share a tank layout; each such group runs as
batches of at most ``--max-tanks`` tanks of one OWSCVectorEnv, one tank per case, each driven through
``env.step`` by ConstantDamping at the case's damping (agents.search.run_candidates). Tanks are independent
(a tank runs the same in any batch, bit for bit on the CPU), so the batching does not change a result.

Window: the one ``owsc run`` of the case measures its power over (solver.bodies.flap_power.flap_power_summary):
the whole wave periods T, at most 5, that end at ``run.duration_s``, none starting before the waves have
reached the last flap and settled (solver.flume.analysis.arrival_time_s: ramp + travel at the group
velocity + 2 T; in a run too short for that, none before duration - 2 T). At WC4: 11.54-20.54 s.
To measure that window on the case's own damping history, each tank's episode starts from the env's
warm start at the first control interval ``w`` (0 < w <= S) and runs to ``run.duration_s`` at the case's
damping, as ``owsc run`` does from t = 0. Only the shared warm-up [0, w] runs at one damping (the
group's lowest); the paddle's waves take seconds to reach a flap, so the flap then has only the
start-up's small motion, whatever its damping. The recipe of benchmarks/gpu_env.sh (``owsc evaluate
--warmup-s t0 --episode-s t1-t0``) would simulate each tank 2.3x less at WC4, but every tank would enter
the window from one warm-up at one damping and then switch: not the run of its case. The control
interval is S shortened to a whole fraction of T, so that the window's ends are samples of the energy
counter. A run that leaves no whole period after w is refused; where owsc run's window would begin
before w (runs shorter than 2 T + w), it begins at w.

Calibration (``--calibrate``): before a layout's first batch, solver.running.calibration runs its
tank without flaps and scales the paddle's design height until the wave at the structure position
(where the first flap stands) is within 2 % (calibration.TOLERANCE) of the target, in at most 3 runs, cached per wave, dp and
tank; every case of the layout then runs with that ``waves.generation_height_scale``. The rows carry
``calibration_factor`` and ``incident_height_measured_m`` (null without --calibrate); the capture
factors stay against the target wave, which the measured one then matches to 2 % (to 4 % in power).

Output, in DIR (default runs/sweep/<grid stem>): ``results.parquet`` and ``results.csv`` (the same rows,
in grid order), one row per case: ``case``, ``layout``, ``shape``, ``wave_condition`` (the config file's
name, e.g. wc4), ``flaps``, ``spacing_wavelengths`` (null for one flap), ``damping`` (N m s/rad per m),
mean PTO power ``power_total_w`` and ``power_<f>_w`` (W/m, from the absorbed-energy counter over the
window), ``capture_factor_total`` and ``capture_factor_<f>`` (over ``incident_energy_flux_w_m``, the
energy flux of the target wave by linear theory, eq. 17 of the paper, 1 m of flap width: the P_inc of
the env's reward and of owsc run's capture_factor), ``angle_amplitude_<f>_rad`` (first harmonic over
the window), ``window_start_s``, ``window_end_s``; ``clean_window_start_s``, ``clean_window_end_s``,
``power_clean_total_w`` and ``capture_factor_clean_total`` over the clean window (clean_window: the whole
periods before the paddle sends the flaps' reflections back, the flaps in the incident wave alone; null where
none fits, as for two flaps, and in tables written before these columns), ``dp_m``, ``particles_per_tank``,
``steps_per_tank`` (the time steps the tank took from still water, its warm start's included, whether simulated
in the batch or loaded from the cache, to its episode's end or its divergence; null in tables written before the
column), ``tanks_in_batch``,
``wall_time_per_tank_s`` (the batch's wall time, env and warm-up included, over its tanks), ``device``,
``excluded_particles`` (fluid particles the tank had excluded at the episode's end, or when it diverged,
with checks.max_excluded_fraction > 0; 0 without; null in tables written before the column), ``diverged`` and ``divergence`` (what failed; null when healthy; dp, particles and device are null where
the shared warm-up diverged, before the env was made). Per-flap columns go up to the grid's
largest flap count; they are null where a case has fewer flaps, and every power, capture factor and
amplitude of a diverged case is null (never NaN). ``sweep.json``: the grid, a hash of its expanded
cases (names and overrides) with ``--set``, ``--control-interval-s`` and ``--calibrate``, the commands.

Backends: ``local`` (default) runs the batches one after another in this process; ``ray`` makes each
batch a Ray task on one GPU or CPU of a cluster (agents.sweep_ray, which says how lost workers are
retried); the table is the same either way.

Resumable: the table is rewritten whole (temporary file + rename) after each batch, so a killed sweep
leaves the last complete table; run the same command again and the cases in the table are skipped
(with ``--retry-diverged``, those whose rows diverged are run again, their old rows kept until the new ones
replace them, e.g. after a fix that the sweep's hash does not see). A
DIR holding a sweep of another grid (another hash) is refused. Inside a batch (local backend), the
episode is checkpointed every ``--checkpoint-every-s`` of wall time (default 120; 0: after every control
interval) to ``DIR/batches/<batch>.npz`` (agents.rollout_checkpoint: the tanks' whole state and the records
so far), and removed once the batch's rows are in the table: a rerun resumes a killed batch at its last
checkpoint, with the rows an uninterrupted batch gives (bit for bit on the CPU) and its
``wall_time_per_tank_s`` counting every process's time. SIGTERM or SIGINT (a ``timeout``, a batch
scheduler) stops the sweep at the end of the control interval it is on, after a checkpoint (exit 128 +
the signal's number), or before the next batch or calibration run; a second signal stops at once
(KeyboardInterrupt, exit 130; the table and the checkpoint are whole, each being written to a temporary
name and renamed). The warm-up before a batch's first interval is not checkpointed but cached
(owsc_env.warm_start), and a calibration continues from the runs it had finished
(solver.running.calibration). A checkpoint is used only by the
batch it was written for, on the same kind of device: rerun with the same ``--max-tanks``; checkpoints
whose cases are all in the table are removed when a sweep ends. ``--time-budget-s S`` (local backend) starts
no batch that would end past S s of wall time by the rate of the batches before it, or before the first by
that of the table's rows from the same card (agents.sweep_budget), but runs the next one in grid order that
fits, so that a device call of fixed length ends between batches and wastes little of its length; the same
command runs the rest. Exit codes: 0 done, 1 a case diverged (its row says how), 2 bad input
(``owsc sweep: error: ...`` naming the cause; a time budget too short for every batch left is one), 3 cases
left by the time budget, 128 + N stopped by signal N.
"""

from __future__ import annotations

import argparse
import contextlib
import fnmatch
import hashlib
import json
import math
import shlex
import sys
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from solver.running.calibration import TOLERANCE

from .device_arg import check_device
from .ray_tasks import add_backend_arguments, check_backend_arguments

TABLE, CSV, META = "results.parquet", "results.csv", "sweep.json"
EXIT_BAD_INPUT = 2  # argparse's code, and a time budget too short for every batch left
EXIT_BUDGET = 3  # --time-budget-s left cases for another run of the same command


@dataclass
class Case:
    name: str
    layout: str
    config_path: str
    overrides: list[str]  # the grid's and --set's
    cfg: object  # solver.config.Config, resolved from the two
    damping: float  # N m s/rad per m, every flap


def load_cases(grid: Path, sets: list[str]) -> list[Case]:
    """Every case of the grid with ``sets`` on top, validated; ValueError naming the case and the cause."""
    import yaml

    from solver.running.grid import GridError, expand_grid, run_configs

    runs = expand_grid(grid)
    try:
        configs = run_configs(runs, sets, grid)
    except GridError as e:  # a run whose config is bad: named as the sweep names its cases
        raise ValueError(f"case {e.run}: {e.message}") from None
    layouts = list((yaml.safe_load(grid.read_text()).get("layouts") or {"run": None}))
    cases, seen = [], {}
    for r, cfg in zip(runs, configs):
        if cfg.case != "waves" or cfg.flaps.count < 1:
            raise ValueError(f"case {r.name}: needs a wave scene with flaps, got case {cfg.case!r} with {cfg.flaps.count} flaps")
        if len(set(cfg.pto.damping)) != 1:
            raise ValueError(f"case {r.name}: pto.damping must be one value for every flap, got {cfg.pto.damping}")
        key = json.dumps(cfg.to_dict(), sort_keys=True, default=str)
        if key in seen:
            raise ValueError(f"cases {seen[key]} and {r.name} have the same config (an axis that changes nothing?)")
        seen[key] = r.name
        layout = max((k for k in layouts if r.name == k or r.name.startswith(f"{k}_")), key=len)
        cases.append(Case(r.name, layout, r.config_path, list(r.overrides) + sets, cfg, cfg.pto.damping[0]))
    return cases


def grid_hash(cases: list[Case], control_interval_s: float, calibrate: bool = False) -> str:
    """Hash of every case's name, config file and overrides (the grid's and --set's), the control interval
    and whether the waves are calibrated."""
    runs = [[c.name, c.config_path, c.overrides] for c in cases]
    extra = {"calibrate": True} if calibrate else {}  # absent when off: the hash of an uncalibrated sweep stays
    text = json.dumps({"runs": runs, "control_interval_s": control_interval_s, **extra}, sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def layout_groups(cases: list[Case]) -> list[list[Case]]:
    """The cases by tank layout (resolved config without pto.damping), in grid order."""
    groups: dict[str, list[Case]] = {}
    for c in cases:
        d = c.cfg.to_dict()
        d["pto"].pop("damping")
        groups.setdefault(json.dumps(d, sort_keys=True, default=str), []).append(c)
    return list(groups.values())


def episode_plan(cfg, control_interval_s: float) -> tuple[float, float, float]:
    """(control interval, warm-up w, episode length), s: the interval a whole fraction of T, the episode
    from w (0 < w <= interval) to run.duration_s in whole intervals. ValueError if no whole period fits."""
    period, end = cfg.waves.period_s, cfg.run.duration_s
    dt = period / math.ceil(period / control_interval_s - 1e-9)
    steps = math.ceil(end / dt - 1e-9) - 1
    if steps * dt < period * (1 - 1e-9):
        raise ValueError(f"run.duration_s = {end:g} s leaves no whole wave period (T = {period:g} s) after the "
                         f"first control interval ({dt:g} s) to measure")
    return dt, end - steps * dt, steps * dt


def measure(t_s, angle_rad, energy_j, damping, scene) -> dict:
    """solver.bodies.flap_power.power_summary of one tank's samples (arrays [sample, flap], ``t_s`` the
    simulation time from w on) over owsc run's window: flap_power_summary's earliest start, but not before w."""
    from solver.bodies.flap_power import power_summary, power_window_earliest_s

    return power_summary(t_s, angle_rad, energy_j, damping, scene.period_s,
                         max(power_window_earliest_s(scene, t_s[-1]), t_s[0]))


CLEAN_START_SLACK_PERIODS = 0.05


def clean_window(t_s, scene) -> tuple[float, float] | None:
    """The clean window of a tank's samples ``t_s`` (s), or None where it holds no whole period: the whole
    periods of the table's window grid (counted back from the last sample, so their ends are samples) that
    begin once full-height waves have reached the last flap and swung it for a period (ramp + x_last / c_g
    + T) and end by the time the first flap's reflection, sent back by the paddle (which absorbs nothing),
    returns to that flap (3 x_first / c_g; owsc_env.warm_start.clean_window_s). Over it the flaps work in
    the incident wave alone, as in an open sea; the table's window, later, holds the re-reflected waves too.
    configs/paper gives 1-2 periods for a single flap, one for a pair at 0.68 L at WC1-3 (none at WC4, whose
    clean span is one period to within milliseconds) and none at 1 or 1.35 L."""
    from owsc_env.warm_start import clean_window_s
    from solver.flume.analysis import arrival_time_s

    t, T = np.asarray(t_s, float), scene.period_s
    start = arrival_time_s(scene, max(scene.flaps_x_m), settle_periods=1)
    end = clean_window_s(scene, 0.0)  # from the paddle's start
    last = t[-1] - math.ceil((t[-1] - end) / T - 1e-9) * T  # the latest period boundary at or before ``end``
    # 5 % of a period of slack at the start: configs/paper's run lengths, rounded to 0.01 s, put a period
    # boundary a few ms before the settling time
    n = math.floor((last - max(start, t[0])) / T + CLEAN_START_SLACK_PERIODS)
    return (last - n * T, last) if n >= 1 else None


def schema(max_flaps: int):
    import pyarrow as pa

    f64, per_flap = pa.float64(), range(max_flaps)
    return pa.schema(
        [("case", pa.string()), ("layout", pa.string()), ("shape", pa.string()), ("wave_condition", pa.string()),
         ("flaps", pa.int64()), ("spacing_wavelengths", f64), ("damping", f64), ("power_total_w", f64)]
        + [(f"power_{f}_w", f64) for f in per_flap] + [("capture_factor_total", f64)]
        + [(f"capture_factor_{f}", f64) for f in per_flap] + [(f"angle_amplitude_{f}_rad", f64) for f in per_flap]
        + [("window_start_s", f64), ("window_end_s", f64), ("clean_window_start_s", f64), ("clean_window_end_s", f64),
           ("power_clean_total_w", f64), ("capture_factor_clean_total", f64), ("incident_energy_flux_w_m", f64), ("dp_m", f64),
           ("particles_per_tank", pa.int64()), ("steps_per_tank", pa.int64()), ("tanks_in_batch", pa.int64()),
           ("wall_time_per_tank_s", f64),
           ("calibration_factor", f64), ("incident_height_measured_m", f64),
           ("device", pa.string()), ("excluded_particles", pa.int64()), ("diverged", pa.bool_()),
           ("divergence", pa.string())])


def write_table(out: Path, rows: list[dict], sch) -> None:
    """results.parquet and results.csv, each written whole to a temporary name and renamed."""
    from solver.running import output

    output.write_table(out / TABLE, out / CSV, rows, sch)


def read_rows(out: Path) -> list[dict]:
    import pyarrow.parquet as pq

    return pq.read_table(out / TABLE).to_pylist() if (out / TABLE).is_file() else []


def checkpoint_path(out: Path, names: list[str]) -> Path:
    """The checkpoint file of the batch of cases ``names`` (in batch order) in the sweep folder ``out``."""
    return out / "batches" / (hashlib.sha256(json.dumps(names).encode()).hexdigest()[:16] + ".npz")


def remove_finished_checkpoints(out: Path, done) -> None:
    """Removes the checkpoints whose cases are all in the table (left by another ``--max-tanks`` or
    ``--only``, or by a kill between a table's write and its batch's clean-up), then ``batches/`` if empty."""
    from .rollout_checkpoint import saved_key

    for f in (out / "batches").glob("*.npz"):
        key = saved_key(f)
        if key is not None and set(json.loads(key)) <= set(done):
            f.unlink(missing_ok=True)
    try:
        (out / "batches").rmdir()
    except OSError:  # absent, or a checkpoint of cases still to run
        pass


def run_batch(batch: list[Case], group: list[Case], control_interval_s: float, device, cache_dir,
              calibration=None, checkpoint=None) -> list[dict]:
    """The rows of ``batch`` (cases of ``group``, one layout) as the tanks of one OWSCVectorEnv; with
    ``calibration`` (solver.running.calibration.Calibration of the layout) its paddle scale; with
    ``checkpoint`` (agents.rollout_checkpoint.RolloutCheckpoint) resumed from and saved to it."""
    from solver.bodies.flap_power import window_mean_power
    from solver.config import parse_override
    from solver.errors import SimulationDiverged

    from . import env_args
    from .search import constant, run_candidates

    first = group[0]  # the env is the group's, whatever the batch
    dt, warmup, episode = episode_plan(first.cfg, control_interval_s)
    dampings = [c.damping for c in group]
    lo, hi = min(dampings), max(dampings)
    overrides = [o for o in first.overrides if parse_override(o)[0] != "pto.damping"] + [f"pto.damping={lo!r}"]
    if calibration is not None:
        overrides.append(f"waves.generation_height_scale={calibration.factor!r}")
    spec = {"config": first.config_path, "overrides": overrides,
            "args": {"control_interval_s": dt, "episode_s": episode, "warmup_s": warmup, "warm_phases": 1,
                     "nu_min": lo, "nu_max": hi if hi > lo else lo + 1.0, "damping_map": "linear"}}
    wall0, venv, failure = time.perf_counter(), None, None
    try:
        venv, _ = env_args.make_vector_env(spec, len(batch), device, cache_dir)
        scores = run_candidates(venv, [constant(c.damping) for c in batch], [0], checkpoint)
    except SimulationDiverged as e:  # in the warm-up: every tank of the batch
        venv, failure = None, str(e)
    wall = checkpoint.wall_time_s() if checkpoint is not None else time.perf_counter() - wall0
    sim = venv.sim if venv is not None else None
    if sim is not None:  # the batch's samples (s, from w on) and clean window, shared by its tanks
        ep, scene = scores.episode, venv.tanks.scene
        t_tank = warmup + ep.t_s
        clean = clean_window(t_tank, scene)
    rows = []
    for i, c in enumerate(batch):
        f = c.cfg.flaps
        row = {**failed_row(c, failure), "dp_m": sim.config.sph.dp if sim else None,
               "particles_per_tank": sim.model.n_per_tank if sim else None, "tanks_in_batch": len(batch),
               "wall_time_per_tank_s": wall / len(batch), "device": sim.device_name if sim else None,
               "calibration_factor": calibration.factor if calibration else None,
               "incident_height_measured_m": calibration.measured_height_m if calibration else None}
        if sim is not None:
            s = measure(t_tank, ep.angle_rad[:, i], ep.energy_j[:, i], ep.damping[:, i], scene)
            power, flux = np.array(s["mean_power_w"]), venv.tanks.flux_w_m
            cause = None
            if ep.diverged[i]:
                cause = ep.divergence[i] or "diverged"
            elif not np.isfinite(power).all():  # the env lets nothing non-finite through; never a NaN in the table
                cause = "non-finite power"
            healthy = cause is None
            if ep.solver_steps is not None:
                row["steps_per_tank"] = int(ep.solver_steps[i])
            if ep.excluded_particles is not None and ep.excluded_particles[i] >= 0:
                row["excluded_particles"] = int(ep.excluded_particles[i])
            row.update({"diverged": not healthy, "divergence": cause,
                        "window_start_s": s["power_window_s"][0], "window_end_s": s["power_window_s"][1],
                        "incident_energy_flux_w_m": flux})
            if clean is not None:
                row.update({"clean_window_start_s": clean[0], "clean_window_end_s": clean[1]})
            if healthy:
                row.update({"power_total_w": float(power.sum()), "capture_factor_total": float(power.sum() / flux)})
                if clean is not None:
                    p_clean = float(window_mean_power(t_tank, ep.energy_j[:, i], *clean).sum())  # [sample, flap]
                    row.update({"power_clean_total_w": p_clean, "capture_factor_clean_total": p_clean / flux})
                for k in range(f.count):
                    row.update({f"power_{k}_w": float(power[k]), f"capture_factor_{k}": float(power[k] / flux),
                                f"angle_amplitude_{k}_rad": s["theta_amplitude_rad"][k]})
        rows.append(row)
    return rows


def run_layout_batch(batch: list[Case], group: list[Case], settings: dict, stop=None) -> list[dict]:
    """The rows of one batch of a layout, its wave calibrated first where ``settings["calibrate"]``
    (cached, so only a layout's first batch pays): what one worker of the sweep does, locally or on Ray.
    ``settings``: control_interval_s, device, cache_dir, calibrate, and for checkpoints inside the batch
    ``out`` (the sweep folder; None: none) and ``checkpoint_every_s``; ``stop``
    (solver.running.runner.StopSignals) ends the batch early at a checkpoint."""
    from solver.errors import RunStopped

    from .rollout_checkpoint import RolloutCheckpoint

    def stop_here(signal_name):  # before the batch's env exists: nothing to checkpoint
        raise RunStopped(settings.get("out"), float("nan"), signal_name, settings.get("command"))

    if stop is not None and stop.received is not None:
        stop_here(stop.received)
    calibration = None
    if settings["calibrate"]:
        from solver.running.calibration import CalibrationFailed, calibrate

        first = group[0]
        try:
            calibration = calibrate(first.cfg, settings["device"], settings["cache_dir"],
                                    log=lambda m: print(f"{first.layout}: {m}", file=sys.stderr))
        except CalibrationFailed as e:  # the layout's cases are rows that say so, and the sweep goes on
            return [failed_row(c, f"wave calibration failed: {e}") for c in batch]
        except RunStopped as e:  # a calibration run's own checkpoint dies with its temporary folder
            stop_here(e.signal_name)
        if not calibration.converged:
            print(f"warning: {first.name}'s wave calibrated to {100 * calibration.error:+.1f} % of its target "
                  f"(not within {100 * TOLERANCE:g} % after {len(calibration.iterations)} runs); its rows carry the best factor",
                  file=sys.stderr)
        if stop is not None and stop.received is not None:  # received in the calibration's last sample
            stop_here(stop.received)
    checkpoint = None
    if settings.get("out") is not None:  # made after the calibration: its wall time is the batch's alone
        names = [c.name for c in batch]
        checkpoint = RolloutCheckpoint(checkpoint_path(Path(settings["out"]), names), json.dumps(names),
                                       settings["checkpoint_every_s"], stop, resume_hint=settings.get("command"))
    return run_batch(batch, group, settings["control_interval_s"], settings["device"], settings["cache_dir"], calibration,
                     checkpoint)


def local_batches(work, settings: dict, stop, budget=None, left: list | None = None):
    """The rows of each (batch, group) of ``work`` in turn, run here (run_layout_batch). With ``budget``
    (agents.sweep_budget.TimeBudget), a batch that would end past it is put in ``left`` and the next one that
    fits runs instead (first fit: a smaller batch, one with its calibration made, fills the time a larger one
    would overrun), so the budget ends with every batch left too large for the time left."""
    if budget is not None and left is None:
        raise ValueError("local_batches: a budget needs a list for the batches it leaves")
    for batch, group in work:
        estimate = budget.estimate(batch, group) if budget is not None else None
        if estimate is not None and not budget.fits(estimate):
            left.append((batch, group))
            continue
        rows = run_layout_batch(batch, group, settings, stop)
        if estimate is not None:
            budget.ran(estimate)
        yield rows


def failed_row(case: Case, cause: str) -> dict:
    """The row of a case that could not run (its powers null, ``diverged`` true with the cause)."""
    f = case.cfg.flaps
    return {"case": case.name, "layout": case.layout, "shape": f.shape, "wave_condition": Path(case.config_path).stem,
            "flaps": f.count, "spacing_wavelengths": f.spacing_wavelengths if f.count > 1 and f.x_m is None else None,
            "damping": case.damping, "diverged": True, "divergence": cause}


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc sweep", description=__doc__.split("\n\n")[0])
    p.add_argument("grid", help="grid YAML file (e.g. configs/paper/grid.yaml, configs/tiny/grid.yaml)")
    p.add_argument("--only", action="append", default=[], metavar="PATTERN",
                   help="run only the cases whose name matches this fnmatch pattern (repeatable: any of them)")
    p.add_argument("--out", default=None, help="the sweep's folder, resumed if it holds this sweep (default runs/sweep/<grid stem>)")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None, help="default: CUDA when present")
    p.add_argument("--max-tanks", type=int, default=64, help="tanks per batch at most (default 64)")
    p.add_argument("--control-interval-s", type=float, default=0.1,
                   help="control interval (s, default 0.1; shortened to a whole fraction of the wave period)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="config override for every case, as for owsc run")
    p.add_argument("--calibrate", action="store_true",
                   help=f"scale each layout's paddle so the empty tank's wave at the structure is within {100 * TOLERANCE:g} %% of the target "
                        "(solver.running.calibration; cached per wave, dp and tank)")
    add_backend_arguments(p, "local: the batches one after another here (default); ray: each batch a Ray task on one GPU "
                             "(--device cuda) or one CPU (pip install -e '.[ray]')")
    p.add_argument("--checkpoint-every-s", type=float, default=120.0,
                   help="local backend: checkpoint a running batch this often (s of wall time, default 120; 0: every "
                        "control interval) so a killed sweep resumes it where it was")
    p.add_argument("--time-budget-s", type=float, default=None, metavar="S",
                   help="local backend: start no batch that would end past S s of this sweep's wall time, by the rate "
                        "of its batches so far (before the first, of the table's rows from this card; with none the first "
                        "always starts), but the next that fits; exit 3 with the cases left, 2 where none fits")
    p.add_argument("--cache-dir", default=None, help="warm-start and calibration cache (default $OWSC_CACHE or ~/.cache/owsc_env)")
    p.add_argument("--retry-diverged", action="store_true",
                   help="run the chosen cases whose rows in the table diverged again (e.g. after a fix); "
                        "their rows are replaced as their batches finish")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def _open_out(out: Path, meta: dict, parser) -> None:
    """Makes ``out`` a folder of this sweep: new, empty, or holding a sweep.json of the same hash."""
    from solver.running import output

    if out.exists() and not out.is_dir():
        parser.error(f"argument --out: {out} is a file; give a folder")
    if out.is_dir() and any(out.iterdir()):
        try:
            old = json.loads((out / META).read_text())
        except (OSError, ValueError):
            parser.error(f"argument --out: {out} is not empty and holds no {META}: not a sweep folder")
        if old.get("grid_hash") != meta["grid_hash"]:
            parser.error(f"argument --out: {out} holds a sweep of another grid, --set, --control-interval-s or "
                         "--calibrate "
                         f"({old.get('grid')}, hash {old.get('grid_hash')}; this sweep's is {meta['grid_hash']}); "
                         "choose another folder")
        meta = {**old, "resumes": old.get("resumes", []) + [meta["command"]]}
    output.write_json(out / META, meta)


def main(argv: list[str] | None = None) -> int:
    started_s = time.perf_counter()  # the time budget counts from here: a device call's clock runs from its start
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser()
    args = parser.parse_args(argv)
    grid = Path(args.grid)
    if not grid.is_file():
        parser.error(f"argument grid: no such file {grid}")
    if args.max_tanks < 1:
        parser.error(f"argument --max-tanks: must be >= 1, got {args.max_tanks}")
    if not (math.isfinite(args.control_interval_s) and args.control_interval_s > 0):
        parser.error(f"argument --control-interval-s: must be finite and > 0, got {args.control_interval_s}")
    if not (math.isfinite(args.checkpoint_every_s) and args.checkpoint_every_s >= 0):
        parser.error(f"argument --checkpoint-every-s: must be finite and >= 0, got {args.checkpoint_every_s}")
    if args.time_budget_s is not None:
        if not (math.isfinite(args.time_budget_s) and args.time_budget_s > 0):
            parser.error(f"argument --time-budget-s: must be finite and > 0, got {args.time_budget_s}")
        if args.backend != "local":
            parser.error("argument --time-budget-s: works with --backend local (Ray runs the batches at once)")
    from solver.running.runner import check_scene

    try:
        cases = load_cases(grid, args.overrides)
    except ValueError as e:  # a bad case, or solver.ConfigError of a bad grid file
        parser.error(str(e))
    for pattern in args.only:
        if not any(fnmatch.fnmatchcase(c.name, pattern) for c in cases):
            parser.error(f"argument --only: {pattern!r} matches no case of {grid}")
    chosen = {c.name for c in cases if not args.only or any(fnmatch.fnmatchcase(c.name, p) for p in args.only)}
    groups = layout_groups(cases)
    warned: dict[str, list[str]] = {}  # each warning once, with the layouts it concerns
    for g in groups:
        if any(c.name in chosen for c in g):
            try:
                episode_plan(g[0].cfg, args.control_interval_s)
                for text in check_scene(g[0].cfg):
                    warned.setdefault(text, []).append(g[0].name)
                if args.calibrate:
                    from solver.running.calibration import empty_tank_config

                    empty_tank_config(g[0].cfg)  # a wave that cannot be calibrated: refused before any run
            except ValueError as e:  # solver.ConfigError too: a layout that cannot be built
                parser.error(f"case {g[0].name}: {e}")
    for text, names in warned.items():
        n = len(names) - 1
        more = f" and {n} more layout{'s' * (n > 1)}" if n else ""
        print(f"owsc sweep: warning: case {names[0]}{more}: {text}", file=sys.stderr)
    check_backend_arguments(args, parser)
    check_device(args, parser, ray_workers_only=True)
    out = Path(args.out) if args.out else Path("runs/sweep") / grid.stem
    command = "owsc sweep " + shlex.join(argv)
    _open_out(out, {"grid": str(grid), "grid_hash": grid_hash(cases, args.control_interval_s, args.calibrate),
                    "calibrate": args.calibrate,
                    "command": command, "set": args.overrides, "control_interval_s": args.control_interval_s,
                    "cases": len(cases),
                    "window": "owsc run's power window of each case, each tank at its damping from the first "
                              "control interval on (agents/sweep.py)"}, parser)

    from solver.running.warp_log import set_warp_log_level

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    order = {c.name: i for i, c in enumerate(cases)}
    sch = schema(max(c.cfg.flaps.count for c in cases))
    rows = {r["case"]: r for r in read_rows(out)}
    # Rows to run again stay in the table on disk until their batch's rows replace them, so a sweep killed
    # meanwhile keeps them.
    retry = {n for n in chosen if args.retry_diverged and n in rows and rows[n]["diverged"]}
    kept = {n: r for n, r in rows.items() if n not in retry}
    try:
        from tqdm import tqdm
    except ImportError:
        tqdm = None
    bar = tqdm(total=len(chosen), initial=len(chosen & kept.keys()), unit="case", disable=args.no_progress,
               dynamic_ncols=True) if tqdm else None
    ran = 0
    work = [(todo[k:k + args.max_tanks], g) for g in groups
            for todo in [[c for c in g if c.name in chosen and c.name not in kept]] for k in range(0, len(todo), args.max_tanks)]
    settings = {"control_interval_s": args.control_interval_s, "device": args.device, "cache_dir": args.cache_dir,
                "calibrate": args.calibrate}
    from solver.errors import RunStopped
    from solver.running.runner import StopSignals

    budget, left = None, []  # left: the batches the time budget leaves for another sweep
    if args.time_budget_s is not None:
        from .sweep_budget import TimeBudget, table_rate

        prior = table_rate(kept.values(), {c.name: c for c in cases}, args.device)
        budget = TimeBudget(args.time_budget_s, args.calibrate, args.cache_dir, start_s=started_s,
                            prior_s_per_work=prior[0] if prior else None)
    # Local: SIGTERM and SIGINT stop at a checkpoint. Ray: signals act as always, and a lost worker's
    # batch is retried whole (agents.sweep_ray).
    with (StopSignals() if args.backend == "local" else contextlib.nullcontext()) as stop:
        if args.backend == "ray":
            from .sweep_ray import run_on_ray

            finished = run_on_ray(work, settings, args.address)
        else:
            local = {**settings, "out": str(out), "checkpoint_every_s": args.checkpoint_every_s, "command": command}
            finished = local_batches(work, local, stop, budget, left)
        try:
            for batch_rows in finished:
                for r in batch_rows:
                    rows[r["case"]] = r
                write_table(out, sorted(rows.values(), key=lambda r: order[r["case"]]), sch)
                checkpoint_path(out, [r["case"] for r in batch_rows]).unlink(missing_ok=True)
                ran += len(batch_rows)
                if bar is not None:
                    bar.update(len(batch_rows))
                if stop is not None and stop.received is not None and ran < sum(len(b) for b, _ in work):
                    raise RunStopped(out, float("nan"), stop.received, command)
        except RunStopped as e:
            if bar is not None:
                bar.close()
            where = (f"in a batch at t = {e.time_s:.4g} s, checkpoint {e.out_dir}" if math.isfinite(e.time_s)
                     else "between batches")
            print(f"owsc sweep: stopped by {e.signal_name} {where}; {ran} cases run now are in {out / TABLE}; "
                  f"resume: {command}", file=sys.stderr)
            return e.exit_code
    if bar is not None:
        bar.close()
    # Not the cases left by the budget: those to retry still have their old rows, and maybe a checkpoint.
    remove_finished_checkpoints(out, set(rows) - {c.name for b, _ in left for c in b})
    diverged = sorted(n for n in chosen if n in rows and rows[n]["diverged"])
    waiting = sum(len(b) for b, _ in left)
    print(f"{len(chosen)} cases ({ran} run now, {len(chosen) - ran - waiting} from the table"
          + (f", {waiting} left by the time budget" if waiting else "") + f"), {len(diverged)} diverged"
          + (f" ({', '.join(diverged[:5])}{', ...' if len(diverged) > 5 else ''})" if diverged else "") + f"; wrote {out}")
    excluded = {n: rows[n]["excluded_particles"] for n in chosen if n in rows and rows[n].get("excluded_particles")}
    if excluded:
        most = max(excluded, key=excluded.get)
        print(f"{len(excluded)} cases excluded fluid particles (checks.max_excluded_fraction), at most {excluded[most]} "
              f"({most}); the table's excluded_particles column has each")
    if waiting and not ran and prior:
        shortest = min(budget.seconds(budget.estimate(b, g)) for b, g in left)
        needed = budget.elapsed_s() + shortest  # the seconds this sweep took to get here count too
        print(f"owsc sweep: error: --time-budget-s {args.time_budget_s:g} s: no batch fits: the shortest of the "
              f"{len(left)} left takes about {shortest:.0f} s at the rate of the {prior[1]} rows the table has "
              f"from this card, after {budget.elapsed_s():.0f} s of start-up; give a budget above {math.ceil(needed)} s, "
              f"or a smaller --max-tanks (now {args.max_tanks}) for shorter batches", file=sys.stderr)
        return EXIT_BAD_INPUT
    if waiting:
        print(f"owsc sweep: --time-budget-s {args.time_budget_s:g} s ({budget.elapsed_s():.0f} s so far) left {waiting} "
              f"cases in {len(left)} batch{'es' * (len(left) != 1)}, each too long for the time left when its turn came; "
              f"resume: {command}",
              file=sys.stderr)
        if args.retry_diverged:
            print("owsc sweep: note: with --retry-diverged the resumed sweep runs every diverged row again, those "
                  "retried now too; leave it out to run only the cases left", file=sys.stderr)
        return EXIT_BUDGET
    return 1 if diverged else 0


if __name__ == "__main__":
    sys.exit(main())
