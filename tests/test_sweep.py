"""owsc sweep (agents/sweep.py): the tiny grid through the env into one table; owsc run's window; a batch
equals its tanks run alone; resume after SIGKILL; divergence rows; bad input (CPU)."""

import json
import math
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pyarrow.parquet as pq
import pytest

from agents import sweep
from helpers import sigterm_when
from solver.bodies.flap_power import flap_power_summary
from solver.config import load_config
from solver.studies.grid_cost import sound_bound_steps
from solver.scene.build import resolve_wave_scene

GRID = "configs/tiny/grid.yaml"
CASES = ["single_damping-0.5", "single_damping-2", "dual_damping-0.5", "dual_damping-2"]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    return tmp_path_factory.mktemp("owsc_cache")


def argv(out, cache, *extra):
    return [GRID, "--device", "cpu", "--out", str(out), "--cache-dir", str(cache), "--no-progress", *extra]


def rows(out):
    return pq.read_table(out / "results.parquet").to_pylist()


def run_killed_after_first_batch(args, out):
    """owsc sweep ARGS in a subprocess, killed with SIGKILL as soon as its first table is written."""
    proc = subprocess.Popen([sys.executable, "-m", "agents.cli", "sweep", *args], stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)
    try:
        deadline = time.monotonic() + 300
        while not (out / "results.parquet").exists() and proc.poll() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        proc.send_signal(signal.SIGKILL)
    finally:
        proc.wait()
    return rows(out)


def test_tiny_grid_killed_and_resumed_gives_the_table(tmp_path, cache, capsys):
    """The tiny grid (2 layouts x 2 dampings, a batch per layout), killed after its first batch: the table
    holds that batch; run again, the sweep runs only the other one, and the table has every case once."""
    out = tmp_path / "sweep"
    before = run_killed_after_first_batch(argv(out, cache, "--max-tanks", "2"), out)
    assert [r["case"] for r in before] == CASES[:2]  # the second batch takes seconds: it was killed in it
    assert sweep.main(argv(out, cache, "--max-tanks", "2")) == 0
    assert "4 cases (2 run now, 2 from the table), 0 diverged" in capsys.readouterr().out
    table = pq.read_table(out / "results.parquet")
    got = table.to_pylist()
    assert [r["case"] for r in got] == CASES and got[:2] == before  # grid order, each once; the first batch untouched
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["grid"] == GRID and len(meta["grid_hash"]) == 16 and meta["command"].startswith("owsc sweep " + GRID)
    assert len(meta["resumes"]) == 1

    per_flap = lambda name: [name.format(f) for f in range(2)]  # noqa: E731
    assert table.column_names == (["case", "layout", "shape", "wave_condition", "flaps", "spacing_wavelengths", "damping",
                                   "power_total_w"] + per_flap("power_{}_w") + ["capture_factor_total"]
                                  + per_flap("capture_factor_{}") + per_flap("angle_amplitude_{}_rad")
                                  + ["window_start_s", "window_end_s", "clean_window_start_s", "clean_window_end_s",
                                     "power_clean_total_w", "capture_factor_clean_total", "incident_energy_flux_w_m", "dp_m",
                                     "particles_per_tank", "steps_per_tank", "tanks_in_batch", "wall_time_per_tank_s",
                                     "calibration_factor",
                                     "incident_height_measured_m", "device", "excluded_particles",
                                     "diverged", "divergence"])
    types = {f.name: f.type for f in table.schema}
    assert all(types[c] == pa.string() for c in ("case", "layout", "shape", "wave_condition", "device", "divergence"))
    assert all(types[c] == pa.int64() for c in ("flaps", "particles_per_tank", "steps_per_tank", "tanks_in_batch"))
    assert types["diverged"] == pa.bool_() and types["power_1_w"] == types["dp_m"] == pa.float64()
    assert pacsv.read_csv(out / "results.csv").to_pylist() == got  # the same rows
    for r in got:
        n = r["flaps"]
        assert r["layout"] == r["case"].split("_")[0] and r["shape"] == "rectangular"
        assert r["wave_condition"] == "single_flap" and r["dp_m"] == 0.02 and r["tanks_in_batch"] == 2
        assert r["spacing_wavelengths"] == (0.5 if n == 2 else None)
        assert not r["diverged"] and r["divergence"] is None and r["device"].startswith("cpu")
        assert r["excluded_particles"] == 0  # exclusion is off in the tiny scene
        assert r["window_start_s"] == pytest.approx(0.1) and r["window_end_s"] == pytest.approx(0.9)  # one period
        assert r["clean_window_start_s"] is None and r["power_clean_total_w"] is None  # 0.9 s: before the waves
        powers = [r[f"power_{f}_w"] for f in range(n)]
        assert all(math.isfinite(p) and p >= 0 for p in powers) and r["power_total_w"] == pytest.approx(sum(powers))
        assert r["capture_factor_total"] == pytest.approx(r["power_total_w"] / r["incident_energy_flux_w_m"])
        assert 0 <= r["capture_factor_total"] <= 0.5 and all(r[f"angle_amplitude_{f}_rad"] >= 0 for f in range(n))
        assert all(r[f"{c}_1{u}"] is None for c, u in (("power", "_w"), ("capture_factor", ""), ("angle_amplitude", "_rad"))
                   if n == 1)
    assert got[2]["particles_per_tank"] > got[0]["particles_per_tank"]  # the second flap
    # Every step is at most the sound bound CFL h / c0 (the solver's time step), so a tank that ran from still
    # water to run.duration_s, its warm start included, took at least duration / bound steps; the acceleration
    # and viscous bounds shorten a step in these calm tanks by a few per cent at most.
    for r, case in zip(got, sweep.load_cases(Path(GRID), []), strict=True):
        least = sound_bound_steps(case.cfg)
        assert least - 1 <= r["steps_per_tank"] <= 1.1 * least, (r["case"], r["steps_per_tank"], least)

    # A row with excluded particles (as configs/paper's cases may have): the summary names the most.
    sweep.write_table(out, [{**r, "excluded_particles": 7 if r["case"] == CASES[1] else 0} for r in got], table.schema)
    assert sweep.main(argv(out, cache)) == 0
    assert (f"1 cases excluded fluid particles (checks.max_excluded_fraction), at most 7 ({CASES[1]})"
            in capsys.readouterr().out)


def test_stopped_inside_a_batch_resumes_it_to_the_same_rows(tmp_path, cache, single_layout, capsys):
    """SIGTERM while the one-flap batch runs (checkpointed every control interval): the sweep stops at a
    checkpoint with exit 143 and no table; run again, it resumes the batch from there, and its rows are
    those of the uninterrupted batch, bit for bit on the CPU, but for the wall time, which adds both
    processes'."""
    out = tmp_path / "sweep"
    args = argv(out, cache, "--only", "single_*", "--checkpoint-every-s", "0")
    code, err = sigterm_when("sweep", args, lambda: bool(list(out.glob("batches/*.npz"))))
    assert code == 128 + signal.SIGTERM, err
    assert "owsc sweep: stopped by SIGTERM in a batch" in err and "resume: owsc sweep" in err
    assert not (out / "results.parquet").exists() and len(list(out.glob("batches/*.npz"))) == 1
    assert sweep.main(args) == 0
    assert "resuming the batch from" in capsys.readouterr().err
    got = rows(out)
    assert not (out / "batches").exists()  # removed once the batch is in the table
    wall = "wall_time_per_tank_s"
    assert [{k: v for k, v in r.items() if k != wall} for r in got] == [
        {k: v for k, v in r.items() if k != wall} for r in single_layout]


def test_checkpoints_of_finished_cases_are_removed(tmp_path):
    """A checkpoint whose cases are all in the table goes when a sweep ends (left by another --max-tanks);
    one naming a case still to run stays, and so does the folder; an unreadable file is left alone."""
    from agents.rollout_checkpoint import META

    def write(names):
        path = sweep.checkpoint_path(tmp_path, names)
        path.parent.mkdir(exist_ok=True)
        np.savez(path, **{META: np.frombuffer(json.dumps({"key": json.dumps(names)}).encode(), np.uint8)})
        return path

    stale, pending = write(["a", "b"]), write(["b", "c"])
    (tmp_path / "batches" / "junk.npz").write_bytes(b"not a checkpoint")
    sweep.remove_finished_checkpoints(tmp_path, {"a", "b"})
    assert not stale.exists() and pending.exists() and (tmp_path / "batches" / "junk.npz").exists()
    (tmp_path / "batches" / "junk.npz").unlink()
    sweep.remove_finished_checkpoints(tmp_path, {"a", "b", "c"})
    assert not (tmp_path / "batches").exists()


def test_a_different_set_is_another_sweep():
    grid = Path(GRID)
    h = lambda sets, dt: sweep.grid_hash(sweep.load_cases(grid, sets), dt)  # noqa: E731
    assert h([], 0.1) == h([], 0.1) and len({h([], 0.1), h(["sph.cfl=0.19"], 0.1), h([], 0.05)}) == 3


@pytest.mark.parametrize("config, overrides", [
    ("configs/paper/wc4.yaml", ["flaps.count=1"]),  # the last 5 periods: 11.54-20.54 s
    ("configs/paper/wc1.yaml", ["flaps.count=2", "flaps.spacing_wavelengths=1.35"]),
    ("configs/tiny/single_flap.yaml", []),  # a run shorter than the arrival: the last 2 periods
])
def test_window_is_owsc_runs(config, overrides):
    """The sweep's samples (from w on, every control interval) give the window owsc run's summary
    (flap_power_summary, samples from t = 0) gives for the same config."""
    cfg = load_config(config, overrides)
    _, scene = resolve_wave_scene(cfg)
    end, n = cfg.run.duration_s, cfg.flaps.count

    def window(t):
        energy = np.repeat((t ** 2)[:, None], n, axis=1)
        return np.sin(t)[:, None].repeat(n, axis=1), energy, np.ones((len(t), n))

    t_run = np.append(np.arange(0, end, cfg.run.output_interval_s), end)
    ran = flap_power_summary(t_run, *window(t_run), scene)["power_window_s"]
    dt, w, episode = sweep.episode_plan(cfg, 0.1)
    t = w + np.arange(round(episode / dt) + 1) * dt
    got = sweep.measure(t, *window(t), scene)["power_window_s"]
    assert 0 < w <= 0.1 and t[-1] == pytest.approx(end) and got == pytest.approx(ran, abs=1e-9)
    if config.endswith("wc4.yaml"):
        assert got == pytest.approx([11.54, 20.54], abs=1e-9)


@pytest.mark.parametrize("wc, overrides, expected", [
    ("wc1", ["flaps.count=1"], 2),  # waves settled at the flap from 7.18 s, its reflection back at 10.21 s
    ("wc4", ["flaps.count=1"], 1),  # 9.74 s to 13.02 s
    ("wc4", ["flaps.count=2", "flaps.spacing_wavelengths=1.35"], 0),  # settled at flap II after flap I's reflection is back
])
def test_the_clean_window_is_the_whole_periods_before_the_paddle_returns_the_reflection(wc, overrides, expected):
    cfg = load_config(f"configs/paper/{wc}.yaml", overrides)
    _, scene = resolve_wave_scene(cfg)
    dt, w, episode = sweep.episode_plan(cfg, 0.1)
    t = w + np.arange(round(episode / dt) + 1) * dt
    got = sweep.clean_window(t, scene)
    if expected == 0:
        assert got is None
        return
    T, c_g = scene.period_s, scene.group_velocity_m_s
    start, end = got
    assert (end - start) / T == pytest.approx(expected)
    assert end <= 3 * min(scene.flaps_x_m) / c_g + 1e-9 < end + T  # the last whole period before the return
    assert start >= scene.ramp_s + max(scene.flaps_x_m) / c_g + T - sweep.CLEAN_START_SLACK_PERIODS * T
    assert min(abs(t - start)) < 1e-9 and min(abs(t - end)) < 1e-9  # both ends are samples
    window = sweep.measure(t, np.sin(t), t ** 2, np.ones_like(t), scene)["power_window_s"]
    assert (window[1] - end) / T == pytest.approx(round((window[1] - end) / T))  # on the window's period grid


def grid_file(tmp_path, axes: str) -> str:
    path = tmp_path / "grid.yaml"
    path.write_text(f"base: configs/tiny/single_flap.yaml\naxes:\n{axes}\n")
    return str(path)


@pytest.mark.parametrize("make_args, cause", [
    (lambda p: [grid_file(p, "  flaps.bogus: [1, 2]")], "'flaps.bogus': unknown key"),
    (lambda p: [grid_file(p, "  pto.damping: [-1.0, 2.0]")], "'pto.damping': dampings must be >= 0"),
    (lambda p: [str(p / "missing.yaml")], "no such file"),
    (lambda p: [GRID, "--only", "single_*", "--only", "triple_*"], "'triple_*' matches no case"),
    (lambda p: [GRID, "--set", "sph.bogus=1"], "'sph.bogus': unknown key"),
    (lambda p: [GRID, "--set", "run.duration_s=0.5"], "leaves no whole wave period"),
    (lambda p: [GRID, "--max-tanks", "0"], "--max-tanks"),
    (lambda p: [GRID, "--checkpoint-every-s", "nan"], "--checkpoint-every-s: must be finite and >= 0"),
    (lambda p: [GRID, "--time-budget-s", "0"], "--time-budget-s: must be finite and > 0"),
    (lambda p: [GRID, "--time-budget-s", "inf"], "--time-budget-s: must be finite and > 0"),
    (lambda p: [GRID, "--time-budget-s", "60", "--backend", "ray"], "--time-budget-s: works with --backend local"),
])
def test_bad_input_exits_2_naming_the_cause(tmp_path, capsys, make_args, cause):
    with pytest.raises(SystemExit) as e:
        sweep.main([*make_args(tmp_path), "--device", "cpu", "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err
    assert e.value.code == 2 and "owsc sweep: error:" in err and cause in err
    assert not (tmp_path / "out").exists()  # bad input leaves no folder


@pytest.mark.parametrize("content, cause", [
    ({"sweep.json": json.dumps({"grid": "other.yaml", "grid_hash": "0123456789abcdef"})}, "holds a sweep of another grid"),
    ({"notes.txt": "x"}, "not a sweep folder"),
])
def test_refuses_a_folder_of_another_sweep(tmp_path, capsys, content, cause):
    out = tmp_path / "out"
    out.mkdir()
    for name, text in content.items():
        (out / name).write_text(text)
    with pytest.raises(SystemExit) as e:
        sweep.main([GRID, "--device", "cpu", "--out", str(out)])
    err = capsys.readouterr().err
    assert e.value.code == 2 and cause in err and str(out) in err
    assert sorted(p.name for p in out.iterdir()) == sorted(content)  # untouched


def test_diverged_tank_is_a_row_with_its_cause(tmp_path, cache):
    """CFL 0.7 breaks the tiny scene at 0.05 s: after the warm-up of 0.02 s (control interval 0.04 s)
    one tank diverges in the episode, the other survives; with CFL 3 the shared warm-up diverges."""
    out = tmp_path / "sweep"
    assert sweep.main(argv(out, cache, "--only", "single_*", "--set", "sph.cfl=0.7", "--control-interval-s", "0.04")) == 1
    assert sweep.main(argv(tmp_path / "warm", cache, "--only", "single_*", "--set", "sph.cfl=3")) == 1
    table = pq.read_table(out / "results.parquet").to_pylist() + rows(tmp_path / "warm")
    diverged = [r for r in table if r["diverged"]]
    assert len(diverged) == 3 and all("simulation diverged" in r["divergence"] for r in diverged)
    powers = [k for k in table[0] if k.startswith(("power", "capture", "angle"))]
    assert all(r[k] is None for r in diverged for k in powers)  # null, not NaN
    healthy = [r for r in table if not r["diverged"]]
    assert len(healthy) == 1 and math.isfinite(healthy[0]["power_0_w"]) and healthy[0]["divergence"] is None
    # The steps count to the divergence (0.05 s of the 0.9 s), not on through the env's autoreset; none where
    # the shared warm-up diverged, before any tank of the env existed.
    (in_episode,) = [r for r in diverged if r["particles_per_tank"] is not None]
    assert 0 < in_episode["steps_per_tank"] < healthy[0]["steps_per_tank"] / 5
    assert all(r["steps_per_tank"] is None for r in diverged if r is not in_episode)


def test_retry_diverged_runs_only_the_diverged_cases_again(tmp_path, cache, capsys):
    """Resumed, a sweep keeps its diverged rows; with --retry-diverged it runs those cases (here they
    diverge again, CFL 0.7 being what breaks them) and nothing else."""
    out = tmp_path / "sweep"
    args = argv(out, cache, "--only", "single_*", "--set", "sph.cfl=0.7", "--control-interval-s", "0.04")
    assert sweep.main(args) == 1
    first = rows(out)
    assert sweep.main(args) == 1 and "2 cases (0 run now, 2 from the table), 1 diverged" in capsys.readouterr().out
    assert sweep.main(args + ["--retry-diverged"]) == 1
    assert "2 cases (1 run now, 1 from the table), 1 diverged" in capsys.readouterr().out
    again = rows(out)
    assert [r["case"] for r in again] == [r["case"] for r in first]
    assert [r for r in again if not r["diverged"]] == [r for r in first if not r["diverged"]]  # kept as it was
    retried = [r for r in again if r["diverged"]]
    assert [r["tanks_in_batch"] for r in first if r["diverged"]] == [2] and [r["tanks_in_batch"] for r in retried] == [1]


def test_time_budget_ends_between_batches_and_the_same_command_runs_the_rest(tmp_path, cache, capsys):
    """A new sweep's budget shorter than one batch runs the first batch (nothing is measured before it) and
    stops before the second with exit 3, its table whole and no checkpoint left; the same command then refuses
    to start a batch it now knows is too long, and without the budget runs the second."""
    out = tmp_path / "sweep"
    args = argv(out, cache, "--time-budget-s", "0.5")
    assert sweep.main(args) == sweep.EXIT_BUDGET
    captured = capsys.readouterr()
    assert [r["case"] for r in rows(out)] == CASES[:2]
    assert "4 cases (2 run now, 0 from the table, 2 left by the time budget)" in captured.out
    assert "left 2 cases in 1 batch, each too long for the time left when its turn came; resume: owsc sweep" in captured.err and not (out / "batches").exists()
    # Resumed with the same short budget, the sweep knows the batch's cost from the table's rows of this card:
    # it starts no batch to be cut off, and says what budget the batch left needs (bad input: no rerun helps).
    before = (out / sweep.TABLE).read_bytes()
    assert sweep.main(args) == sweep.EXIT_BAD_INPUT
    err = capsys.readouterr().err
    said = re.search(r"--time-budget-s 0.5 s: no batch fits: the shortest of the 1 left takes about (\d+) s at the "
                     r"rate of the 2 rows the table has from this card, after (\d+) s of start-up; give a budget above "
                     r"(\d+) s, or a smaller --max-tanks \(now \d+\) for shorter batches", err)
    assert said and int(said[3]) >= int(said[1]) + int(said[2]) - 1, err
    assert (out / sweep.TABLE).read_bytes() == before
    assert sweep.main(argv(out, cache)) == 0
    assert "4 cases (2 run now, 2 from the table), 0 diverged" in capsys.readouterr().out
    assert [r["case"] for r in rows(out)] == CASES


def test_time_budget_runs_a_later_batch_that_fits_in_place_of_one_that_does_not(monkeypatch):
    """First fit: a batch too long for the time left is left for the next sweep, and a later one that fits runs
    (local_batches with a budget of fixed answers: no solver run)."""
    ran = []
    monkeypatch.setattr(sweep, "run_layout_batch", lambda batch, group, settings, stop: ran.append(batch) or batch)

    class Budget:  # fits whatever is under 10 units of work
        estimate = staticmethod(lambda batch, group: len(batch))
        fits = staticmethod(lambda work: work < 10)
        ran = staticmethod(lambda work: None)

    work = [(["a"] * 3, "g1"), (["b"] * 20, "g2"), (["c"] * 2, "g3"), (["d"] * 11, "g4")]
    left = []
    assert list(sweep.local_batches(work, {}, None, Budget(), left)) == [["a"] * 3, ["c"] * 2]
    assert ran == [["a"] * 3, ["c"] * 2] and left == [work[1], work[3]]


def test_time_budget_counts_a_calibration_not_yet_made(tmp_path):
    """The budget's estimate of a batch: tanks x particles x sound-bound steps, and, where the layout's
    calibration is neither cached nor made in this sweep, its two empty-tank runs on top."""
    from agents.sweep_budget import CALIBRATION_OVER_BATCHED, BatchWork, TimeBudget
    from solver.running.calibration import result_path
    from solver.studies import grid_cost

    cfg = load_config("configs/tiny/single_flap.yaml", ["run.duration_s=6"])
    group = [sweep.Case("single_damping-0.5", "single", "configs/tiny/single_flap.yaml", ["run.duration_s=6"], cfg, 0.5)]
    particles, steps = grid_cost.tank_work(cfg)
    key, calibration = grid_cost.calibration_work(cfg)
    plain = TimeBudget(60, calibrate=False, cache_dir=tmp_path).estimate(group * 3, group)
    assert plain.work == pytest.approx(3 * particles * steps) and plain.calibration_key is None
    budget = TimeBudget(60, calibrate=True, cache_dir=tmp_path)
    first = budget.estimate(group * 3, group)
    assert first.work == pytest.approx(3 * particles * steps + grid_cost.CALIBRATION_RUNS * CALIBRATION_OVER_BATCHED * calibration)
    assert budget.fits(first)  # nothing measured yet: the first batch always starts
    budget.ran(first)
    assert budget.estimate(group, group).work == pytest.approx(particles * steps)  # calibrated now
    result_path(key, tmp_path).parent.mkdir(parents=True)
    result_path(key, tmp_path).write_text("{}")
    assert TimeBudget(60, calibrate=True, cache_dir=tmp_path).estimate(group, group).work == pytest.approx(particles * steps)
    # at the rate of the batch it ran (its work over the seconds since the budget began): a batch 1e9 times
    # larger ends past 60 s, one 1e9 times smaller within them
    assert not budget.fits(BatchWork(first.work * 1e9, None)) and budget.fits(BatchWork(first.work * 1e-9, None))


def test_time_budget_counts_one_run_for_a_calibration_whose_sibling_is_made(tmp_path):
    """A layout whose sibling tank (the same empty tank up to its length: here the pair beside the single flap)
    has a converged calibration in the cache (made earlier in this sweep or before) starts from the sibling's
    factor: one run, not two; a sibling that did not converge is no first guess."""
    import json

    from agents.sweep_budget import CALIBRATION_OVER_BATCHED, TimeBudget
    from solver.running.calibration import cache_key, empty_tank_config, result_path
    from solver.studies import grid_cost

    tiny = "configs/tiny/single_flap.yaml"
    single = load_config(tiny, ["run.duration_s=6"])
    dual = load_config(tiny, ["run.duration_s=6", "flaps.count=2", "flaps.spacing_wavelengths=0.5"])
    group = [sweep.Case("dual", "dual", tiny, [], dual, 0.5)]
    (s_key, _, s_up), (d_key, d_run, d_up) = grid_cost.calibration_plan(single), grid_cost.calibration_plan(dual)
    assert s_up == d_up and s_key != d_key  # siblings, with calibrations of their own
    d_particles, d_steps = grid_cost.tank_work(dual)
    runs = lambda n: d_particles * d_steps + n * CALIBRATION_OVER_BATCHED * d_run
    estimate = lambda: TimeBudget(60, calibrate=True, cache_dir=tmp_path).estimate(group, group).work
    assert estimate() == pytest.approx(runs(grid_cost.CALIBRATION_RUNS))
    empty = empty_tank_config(single)
    assert cache_key(empty) == s_key
    stored = lambda converged: json.dumps({"key": s_key, "converged": converged, "tolerance": 0.02, "factor": 1.0,
                                           "empty_tank": empty.to_dict()})  # as calibrate() stores it
    result_path(s_key, tmp_path).parent.mkdir(parents=True)
    result_path(s_key, tmp_path).write_text(stored(False))
    assert estimate() == pytest.approx(runs(grid_cost.CALIBRATION_RUNS))
    result_path(s_key, tmp_path).write_text(stored(True))
    assert estimate() == pytest.approx(runs(grid_cost.SIBLING_CALIBRATION_RUNS))


def test_time_budget_takes_the_rate_of_the_tables_rows_from_the_same_card_before_its_first_batch():
    """table_rate: the seconds per unit of work of the healthy rows run on the device's card (rows of another card,
    diverged ones, rows without a time and cases not in the sweep left out); with it the first batch starts only
    if it fits, without it always."""
    from agents.sweep_budget import BatchWork, TimeBudget, table_rate
    from solver.studies import grid_cost

    cfg = load_config("configs/tiny/single_flap.yaml")
    cases = {n: sweep.Case(n, "single", "configs/tiny/single_flap.yaml", [], cfg, 0.5) for n in "abcdef"}
    particles, steps = grid_cost.tank_work(cfg)
    import warp as wp

    cpu = f"cpu ({wp.get_device('cpu').name})"  # Warp names the CPU by platform.processor(): x86_64, arm, CPU, ...
    row = lambda case, wall, device=cpu, diverged=False: {
        "case": case, "wall_time_per_tank_s": wall, "device": device, "diverged": diverged}
    rows = [row("a", 2.0), row("b", 4.0), row("c", 100.0, device="cuda:0 (NVIDIA H100 80GB HBM3)"),
            row("d", 100.0, diverged=True), row("e", None), row("f", float("nan")), row("z", 100.0)]
    rate, used = table_rate(rows, cases, "cpu")
    assert used == 2 and rate == pytest.approx(6.0 / (2 * particles * steps))
    assert table_rate(rows[2:], cases, "cpu") is None
    tank = BatchWork(particles * steps, None)
    assert TimeBudget(60, False, prior_s_per_work=rate).seconds(tank) == pytest.approx(3.0)
    assert TimeBudget(60, False, prior_s_per_work=rate).fits(tank)
    assert not TimeBudget(2.5, False, prior_s_per_work=rate).fits(tank)
    assert TimeBudget(2.5, False).fits(tank) and TimeBudget(2.5, False).seconds(tank) is None


@pytest.fixture(scope="module")
def single_layout(tmp_path_factory, cache):
    """The rows of the one-flap layout's batch (2 tanks), run uninterrupted."""
    out = tmp_path_factory.mktemp("single") / "sweep"
    assert sweep.main(argv(out, cache, "--only", "single_*")) == 0
    return rows(out)


def test_a_batch_equals_its_tanks_alone(tmp_path, cache, single_layout):
    """Tanks are independent and the env does not depend on the batch: one case alone (a batch of one)
    gives the same numbers, bit for bit on the CPU, as in the batch of its layout."""
    assert sweep.main(argv(tmp_path / "alone", cache, "--only", "single_damping-2")) == 0
    both, (alone,) = single_layout, rows(tmp_path / "alone")
    assert [r["tanks_in_batch"] for r in both] == [2, 2] and alone["tanks_in_batch"] == 1
    same = [k for k in alone if k.startswith(("power", "capture", "angle", "window"))]
    assert {k: both[1][k] for k in same} == {k: alone[k] for k in same}
    assert both[0]["power_0_w"] != both[1]["power_0_w"]  # and the two dampings differ


def test_power_is_owsc_runs(tmp_path, cache):
    """With the waves at the flap (a 3.59 s run of the tiny scene), the sweep's tank at damping 2 (the shared
    warm-up at the layout's 0.5) absorbs what ``owsc run`` of that case does over the same window, and over
    the clean window (one period, 2.79-3.59 s, before the paddle returns the flap's reflection at 3.60 s):
    the two differ only in where their time steps land (a sample every 0.02 s, a control step every 0.1 s):
    +1.2 % over the window (2 periods) and +2.3 % over the clean one when written (+0.19 % at 2 s before)."""
    from solver.bodies.flap_power import window_mean_power
    from solver.cli import main as solver_main

    duration = ["--set", "run.duration_s=3.59"]
    assert sweep.main(argv(tmp_path / "sweep", cache, "--only", "single_damping-2", *duration)) == 0
    (row,) = rows(tmp_path / "sweep")
    assert solver_main(["run", GRID.replace("grid", "single_flap"), "--set", "pto.damping=2", *duration, "--device",
                        "cpu", "--out", str(tmp_path / "run"), "--no-progress"]) == 0
    run = json.loads((tmp_path / "run" / "summary.json").read_text())
    record = np.genfromtxt(tmp_path / "run" / "timeseries.csv", delimiter=",", names=True)
    _, scene = resolve_wave_scene(load_config(GRID.replace("grid", "single_flap"), ["run.duration_s=3.59"]))
    clean = sweep.clean_window(record["t_s"], scene)
    assert [row["clean_window_start_s"], row["clean_window_end_s"]] == pytest.approx(clean, abs=1e-9)
    assert clean == pytest.approx((2.79, 3.59), abs=1e-9)
    clean_power = window_mean_power(record["t_s"], record["energy_0_j"][:, None], *clean)[0]
    assert row["power_clean_total_w"] == pytest.approx(clean_power, rel=0.05)
    assert row["capture_factor_clean_total"] == pytest.approx(row["power_clean_total_w"] / row["incident_energy_flux_w_m"])
    assert [row["window_start_s"], row["window_end_s"]] == pytest.approx(run["power_window_s"], abs=1e-9)
    assert row["power_0_w"] == pytest.approx(run["mean_power_w"][0], rel=0.02)
    assert row["capture_factor_total"] == pytest.approx(run["capture_factor"], rel=0.02)
    assert row["angle_amplitude_0_rad"] == pytest.approx(run["theta_amplitude_rad"][0], rel=0.02)


def test_calibrated_sweep_designs_the_paddle_for_the_factor(tmp_path, cache, monkeypatch):
    """--calibrate: each layout's factor (here a stand-in for solver.running.calibration.calibrate) goes
    into the env's paddle and into the rows, and sweep.json says the sweep is calibrated."""
    from solver.running import calibration as cal

    seen = []

    def fake_calibrate(cfg, device, cache_dir, log=print):
        seen.append(cfg.flaps.count)
        return cal.Calibration(factor=1.25, target_height_m=cfg.waves.height_m, measured_height_m=cfg.waves.height_m,
                               converged=True, iterations=[], key="k")

    import agents.env_args as env_args

    made, original = [], env_args.make_vector_env

    def spy_make(spec, n, device, cache_dir):
        made.append(spec["overrides"])
        return original(spec, n, device, cache_dir)

    monkeypatch.setattr(env_args, "make_vector_env", spy_make)
    monkeypatch.setattr(cal, "calibrate", fake_calibrate)
    monkeypatch.setattr(cal, "empty_tank_config", lambda cfg: cfg)  # the tiny grid's 0.9 s runs hold no measurement
    out = tmp_path / "calibrated"
    assert sweep.main(argv(out, cache, "--only", "single_*", "--calibrate")) == 0
    assert seen == [1] and all("waves.generation_height_scale=1.25" in o for o in made)
    table = rows(out)
    assert [r["calibration_factor"] for r in table] == [1.25, 1.25]
    assert all(r["incident_height_measured_m"] == pytest.approx(0.04) for r in table)
    assert json.loads((out / "sweep.json").read_text())["calibrate"] is True


def test_calibrated_sweep_of_runs_too_short_is_refused_before_any_run(tmp_path, cache, capsys):
    out = tmp_path / "short"
    with pytest.raises(SystemExit) as exc:
        sweep.main(argv(out, cache, "--calibrate"))
    assert exc.value.code == 2 and "run.duration_s" in capsys.readouterr().err and not out.exists()


def test_a_scheme_warning_is_printed_once_before_the_sweep(tmp_path, capsys):
    """A sweep warns of its settings as owsc run does (here a CFL beyond the checked range), once for all
    its layouts, before any work: the folder of another sweep is refused after the warning."""
    out = tmp_path / "out"
    out.mkdir()
    (out / "notes.txt").write_text("x")
    with pytest.raises(SystemExit):
        sweep.main([GRID, "--set", "sph.cfl=0.6", "--device", "cpu", "--out", str(out)])
    err = capsys.readouterr().err
    assert err.count("sph.cfl = 0.6 is above 0.4") == 1 and "owsc sweep: warning: case " in err
    assert "and 1 more layout:" in err  # the tiny grid's two layouts, one line


def test_records_keep_the_step_counts_through_a_checkpoint_and_read_an_older_one_without_them():
    """The episode's step counts go into the checkpoint's arrays and come back; a checkpoint written before
    they were recorded gives None (the row's steps_per_tank null), not zeros."""
    from agents.rollout import Records

    zeros = [np.zeros((2, 1))]
    rec = Records(zeros, zeros, zeros, zeros, np.zeros(2, bool), ["", ""], np.array([5, 7]))
    arrays = rec.to_arrays()
    assert Records.from_arrays(arrays).solver_steps.tolist() == [5, 7]
    del arrays["solver_steps"]
    assert Records.from_arrays(arrays).solver_steps is None
