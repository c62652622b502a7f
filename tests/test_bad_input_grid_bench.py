"""Bad input to owsc grid, owsc bench and the owsc command itself (docs/bad_input.md): each is refused with
exit 2 and an error naming the file, the run and the field (or the option), never a traceback, before any
simulation runs. No test here runs a simulation: grids are listed, and where a run would start, run_case,
run_bench or the simulator is replaced by one that records the call."""

import math
import os
import subprocess
import sys
from pathlib import Path

import pytest

from solver.cli import main
from solver.running.grid import GridError, expand_grid, run_configs

ROOT = Path(__file__).resolve().parents[1]
TINY = str(ROOT / "configs/tiny/single_flap.yaml")
# configs/tiny/grid.yaml with an absolute base: 2 layouts x 2 dampings
TINY_GRID = f"""base: {TINY}
axes:
  pto.damping: [0.5, 2.0]
layouts:
  single:
    flaps.count: 1
    run.duration_s: 0.9
  dual:
    flaps.count: 2
    flaps.spacing_wavelengths: 0.5
    run.duration_s: 0.9
"""


def _owsc(*args, module="agents.cli"):
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    return subprocess.run([sys.executable, "-m", module, *args], capture_output=True, text=True, timeout=300,
                          cwd=ROOT, env=env)


def _grid(tmp_path, text, name="g.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


@pytest.fixture
def no_runs(monkeypatch):
    """run_case and run_bench replaced: a call is recorded (and returns at once), so a test can tell that
    nothing would have run."""
    import solver.running.bench as bench
    import solver.running.runner as runner

    calls = []
    monkeypatch.setattr(runner, "run_case", lambda cfg, out, **kw: calls.append(("run_case", str(out))) or {})
    monkeypatch.setattr(bench, "run_bench", lambda sizes, device, **kw: calls.append(("run_bench", sizes)) or [])
    return calls


# ------------------------------------------------------------------ a grid file that is not a grid (item 1)

@pytest.mark.parametrize("text, field, words", [
    ("base: configs/tiny/single_flap.yaml\naxes: [\n", "grid", "invalid YAML at line 3"),  # yaml ScannerError
    ("base: configs/tiny/single_flap.yaml\naxes:\n  pto.damping: [0.5\n", "grid", "invalid YAML"),
    ("base: configs/tiny/single_flap.yaml\nlayouts:\n  single: 5\n", "grid.layouts.single", "a layout must be a mapping"),
    ("base: configs/tiny/single_flap.yaml\nlayouts: [single, dual]\n", "grid.layouts", "must be a mapping"),
    ("base: configs/tiny/single_flap.yaml\naxes: 5\n", "grid.axes", "must be a mapping"),
    ("base: 5\n", "grid.base", "must be a config path"),
    ("base: configs/paper/wc{wc\naxes:\n  wc: [1]\n", "grid.base", "placeholders"),
    ("base: configs/paper/wc{0}.yaml\naxes:\n  wc: [1]\n", "grid.base", "not an axis name"),
    ("- base\n", "grid", "a grid file is a mapping"),
    ("", "grid", "a grid file is a mapping"),
])
def test_a_broken_grid_file_names_the_file_and_the_field(tmp_path, capsys, text, field, words):
    path = _grid(tmp_path, text)
    with pytest.raises(GridError) as info:
        expand_grid(path)
    assert info.value.field == field and info.value.path == path and info.value.run is None
    assert path in str(info.value) and words in str(info.value)
    assert main(["grid", path, "--list"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and out.err.startswith(f"owsc grid: error: grid {path}: ") and words in out.err


def test_a_folder_or_a_missing_file_as_the_grid(tmp_path, capsys):
    for path, words in ((tmp_path, "is a folder"), (tmp_path / "none.yaml", "no such grid file")):
        with pytest.raises(GridError, match=words) as info:
            expand_grid(path)
        assert info.value.field == "grid"
        assert main(["grid", str(path), "--list"]) == 2
        assert f"grid {path}: {words}" in capsys.readouterr().err


def test_owsc_grid_on_a_broken_file_prints_no_traceback(tmp_path):
    for text in ("base: configs/tiny/single_flap.yaml\naxes: [\n", "base: x.yaml\nlayouts:\n  single: 5\n", "base: 5\n"):
        r = _owsc("grid", _grid(tmp_path, text), "--list")
        assert r.returncode == 2 and "Traceback" not in r.stderr and "owsc grid: error: grid " in r.stderr, r.stderr
    r = _owsc("grid", str(tmp_path), "--list")
    assert r.returncode == 2 and "Traceback" not in r.stderr and "is a folder" in r.stderr, r.stderr


@pytest.mark.parametrize("text, field", [
    # a fixed key without a dot was dropped without a word
    (f"base: {TINY}\nlayouts:\n  single:\n    count: 1\n", "grid.layouts.single.count"),
    # an axis that is neither a config key nor a placeholder of base: runs of the same config
    (f"base: {TINY}\naxes:\n  damping: [1, 2]\n", "grid.axes.damping"),
    # a layout's fixed value of a grid axis was overridden by the axis without a word
    (f"base: {TINY}\naxes:\n  pto.damping: [1, 2]\nlayouts:\n  single:\n    pto.damping: 5\n",
     "grid.layouts.single.pto.damping"),
    # two runs of one name (one folder)
    (f"base: {TINY}\naxes:\n  pto.damping: [1, 1.0]\n", "grid.axes"),
    (f"base: {TINY}\naxes:\n  pto.damping: [1.0000001, 1.0000002]\n", "grid.axes"),
    (f"base: {TINY}\naxes:\n  pto.damping: [1, null]\n", "grid.axes.pto.damping"),
    (f"base: {TINY}\nlayouts:\n  single:\n    pto.damping: []\n", "grid.layouts.single.pto.damping"),
    (f"base: {TINY}\nlayouts:\n  a/b:\n    flaps.count: 1\n", "grid.layouts.a/b"),
    (f"base: {TINY}\naxes:\n  flaps.shape: [a/b]\n", "grid.axes"),
])
def test_grid_keys_that_would_be_ignored_or_clash_are_named(tmp_path, text, field):
    with pytest.raises(GridError) as info:
        expand_grid(_grid(tmp_path, text))
    assert info.value.field == field, str(info.value)


# ------------------------------------------------------------------ --list builds every run's config (item 2)

@pytest.mark.parametrize("text, sets, run, field", [
    (TINY_GRID.replace("pto.damping:", "pto.dampng:"), [], "single_dampng-0.5", "pto.dampng"),
    (TINY_GRID.replace("flaps.count: 2", "flaps.cont: 2"), [], "dual_damping-0.5", "flaps.cont"),
    (TINY_GRID.replace("[0.5, 2.0]", "[nan, -2]"), [], "single_damping-nan", "pto.damping[0]"),
    (TINY_GRID.replace("[0.5, 2.0]", "[0.5, -2]"), [], "single_damping--2", "pto.damping"),
    (TINY_GRID.replace(TINY, TINY.replace("single_flap", "nope")), [], "single_damping-0.5",
     TINY.replace("single_flap", "nope")),
    (TINY_GRID, ["foo=1"], "single_damping-0.5", "foo"),
    (TINY_GRID, ["flaps.count=x"], "single_damping-0.5", "flaps.count"),
])
def test_grid_list_refuses_a_run_whose_config_is_bad(tmp_path, capsys, no_runs, text, sets, run, field):
    path = _grid(tmp_path, text)
    args = ["grid", path, "--list"] + [a for s in sets for a in ("--set", s)]
    assert main(args) == 2
    out = capsys.readouterr()
    assert out.out == "", "nothing is listed"
    assert out.err.startswith(f"owsc grid: error: grid {path}, run {run}: config field '{field}': "), out.err
    with pytest.raises(GridError) as info:
        run_configs(expand_grid(path), sets, path)
    assert info.value.field == field and info.value.run == run
    assert main(args[:3] + ["--only", run] + args[3:]) == 2, "the bad run chosen alone is refused too"
    assert no_runs == []


def test_grid_set_without_equals_names_set_and_a_good_set_is_listed(tmp_path, capsys):
    path = _grid(tmp_path, TINY_GRID)
    assert main(["grid", path, "--list", "--set", "foo"]) == 2
    out = capsys.readouterr()
    assert out.out == "" and "owsc grid: error: config field '--set': 'foo': an override must look like KEY=VALUE" in out.err
    assert main(["grid", path, "--list", "--set", "run.duration_s=0.5"]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == ["single_damping-0.5", "single_damping-2", "dual_damping-0.5",
                                                   "dual_damping-2"]
    assert all(line.endswith("--set run.duration_s=0.5") for line in lines)


def test_grid_refuses_a_bad_run_before_running_any(tmp_path, capsys, no_runs):
    """Without --list too: a run whose config (or scene) is bad stops the grid before its first run,
    where it used to stop it when its turn came."""
    out = tmp_path / "runs"
    bad_config = TINY_GRID.replace("[0.5, 2.0]", "[0.5, -2]")  # the 2nd run of each layout
    bad_scene = TINY_GRID.replace("flaps.spacing_wavelengths: 0.5", "flaps.spacing_wavelengths: [0.5, 0.05]")
    for text, run, field in ((bad_config, "single_damping--2", "pto.damping"),
                             (bad_scene, "dual_damping-0.5_spacing_wavelengths-0.05", "flaps.spacing_wavelengths")):
        path = _grid(tmp_path, text)
        assert main(["grid", path, "--out", str(out), "--device", "cpu"]) == 2
        err = capsys.readouterr().err
        assert f"owsc grid: error: grid {path}, run {run}: config field '{field}'" in err, err
        assert no_runs == [] and not out.exists()


# ------------------------------------------------------------------ owsc bench (item 3)

@pytest.mark.parametrize("sizes, words", [
    ("inf", "not a finite particle count"),  # OverflowError
    ("1e400", "more than 400,000,000 particles"),  # OverflowError
    ("20k,-inf", "too few particles"),  # OverflowError
    ("1e9", "more than 400,000,000 particles"),  # ran out of 32-bit particle ids after the sizes before it
    ("1000.5", "not a whole number"),  # was cut to 1000
    ("20k,,40k", "cannot read ''"),
])
def test_bench_sizes_are_checked_before_the_benchmark(capsys, no_runs, sizes, words):
    assert main(["bench", "--device", "cpu", "--sizes", sizes]) == 2
    err = capsys.readouterr().err
    assert err.startswith("owsc bench: error: config field '--sizes': ") and words in err, err
    assert no_runs == []


def test_bench_out_is_checked_before_the_benchmark(tmp_path, capsys, no_runs):
    """--out a folder (or in a folder that does not exist) was found when the results were written, and lost them."""
    (tmp_path / "file").write_text("")
    for out, words in ((tmp_path, "is a folder"), (tmp_path / "no" / "b.json", "does not exist"),
                       (tmp_path / "file" / "b.json", "does not exist")):
        assert main(["bench", "--device", "cpu", "--sizes", "20k", "--out", str(out)]) == 2
        err = capsys.readouterr().err
        assert err.startswith("owsc bench: error: config field '--out': ") and words in err, err
    assert no_runs == []
    assert main(["bench", "--device", "cpu", "--sizes", "20k", "--out", str(tmp_path / "b.json")]) == 0
    assert no_runs == [("run_bench", [20_000])] and (tmp_path / "b.json").is_file()


def test_bench_set_and_steps_are_checked_before_the_device(capsys, no_runs):
    assert main(["bench", "--sizes", "20k", "--set", "sph"]) == 2
    assert "config field '--set': 'sph'" in capsys.readouterr().err
    assert main(["bench", "--sizes", "20k", "--steps", "0"]) == 2
    assert "config field '--steps': must be at least 1, got 0" in capsys.readouterr().err
    assert no_runs == []


@pytest.mark.parametrize("kwargs, words", [
    (dict(sizes=[math.inf]), "sizes must be whole particle counts"),
    (dict(sizes=[1000.5]), "sizes must be whole particle counts"),
    (dict(sizes=[10**10]), "sizes must be whole particle counts"),
    (dict(sizes=[]), "sizes is empty"),
    (dict(sizes=[20_000], steps=0), "steps must be a whole number"),
    (dict(sizes=[20_000], warmup_steps=-1), "warmup_steps must be a whole number"),
])
def test_run_bench_checks_its_arguments_before_building_a_scene(monkeypatch, kwargs, words):
    import solver.scene.build as build
    from solver.running.bench import run_bench

    def built(cfg):
        raise AssertionError("a scene was built")

    monkeypatch.setattr(build, "build_scene", built)
    with pytest.raises(ValueError, match=words):
        run_bench(device="cpu", **kwargs)


# ------------------------------------------------------------------ an unknown command (item 4)

def test_an_unknown_command_lists_every_command():
    from agents.cli import AGENT_COMMANDS

    r = _owsc("foo")
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert "owsc: error: argument command: invalid choice: 'foo'" in r.stderr
    for name in ["run", "grid", "bench", "calibrate", "config-table", *AGENT_COMMANDS]:
        assert f"'{name}'" in r.stderr, (name, r.stderr)
    assert "train-many" in r.stderr.splitlines()[0]  # the usage line too
    r = _owsc("run", "--set", "sph.dp=-1", TINY)  # a known command is the solver's, as before
    assert r.returncode == 2 and "owsc run: error: config field 'sph.dp'" in r.stderr


def test_grid_only_checks_the_chosen_runs(tmp_path, capsys):
    """A --set that only the chosen runs can take (two flap positions for the dual layout) is listed: the runs
    --only leaves out are not built."""
    path = _grid(tmp_path, TINY_GRID)
    assert main(["grid", path, "--only", "dual", "--set", "flaps.x_m=[1.0,1.5]", "--list"]) == 0
    assert [line.split()[0] for line in capsys.readouterr().out.splitlines()] == ["dual_damping-0.5", "dual_damping-2"]


def test_a_relative_base_not_found_says_where_it_was_read_from(tmp_path, monkeypatch, capsys, no_runs):
    """A grid's base path is read from the working directory: run elsewhere than the repository root,
    owsc grid and owsc sweep say so beside "config file not found" (a file that is there gets no hint)."""
    from agents import sweep

    path = _grid(tmp_path, TINY_GRID.replace(TINY, "configs/tiny/single_flap.yaml"))
    monkeypatch.chdir(tmp_path)
    assert main(["grid", path, "--list"]) == 2
    hint = f"config file not found (a grid's base path is read from the working directory, {tmp_path}, not from the grid file's folder)"
    assert hint in capsys.readouterr().err
    with pytest.raises(SystemExit) as info:
        sweep.main([path, "--out", str(tmp_path / "sweep"), "--no-progress"])
    assert info.value.code == 2 and hint in capsys.readouterr().err and not (tmp_path / "sweep").exists()
    monkeypatch.chdir(ROOT)
    assert main(["grid", path, "--list"]) == 0 and "working directory" not in capsys.readouterr().err
