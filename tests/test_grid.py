"""The paper's case grid: 576 runs (144 single, 432 dual), each a valid config."""

import pytest

from solver.errors import ConfigError
from solver.running.grid import expand_grid


def test_paper_grid_has_576_valid_runs():
    runs = expand_grid("configs/paper/grid.yaml")
    assert len(runs) == 576
    assert sum(r.name.startswith("single") for r in runs) == 144
    assert sum(r.name.startswith("dual") for r in runs) == 432
    assert len({r.name for r in runs}) == 576
    cfg = next(r for r in runs if r.name == "dual_wc-6_shape-diamond_damping-40_spacing_wavelengths-1.35").config()
    assert cfg.flaps.count == 2 and cfg.flaps.shape == "diamond" and cfg.pto.damping == [40.0]
    assert cfg.flaps.spacing_wavelengths == 1.35 and cfg.waves.period_s == 2.0
    for r in runs[::37]:
        r.config()  # validated on load


def test_bad_grid_names_the_field(tmp_path):
    p = tmp_path / "g.yaml"
    p.write_text("base: configs/paper/wc{wc}.yaml\naxes:\n  flaps.shape: []\n")
    with pytest.raises(ConfigError) as info:
        expand_grid(p)
    assert info.value.field == "grid.axes.flaps.shape"


def test_grid_runs_and_a_rerun_repeats_nothing(tmp_path, capsys):
    import json

    from solver.cli import main

    grid = tmp_path / "g.yaml"
    grid.write_text("base: configs/tiny/single_flap.yaml\naxes:\n  pto.damping: [0.5, 2.0]\n")
    out = tmp_path / "runs"
    args = ["grid", str(grid), "--out", str(out), "--device", "cpu", "--set", "run.duration_s=0.1"]
    assert main(args) == 0
    first = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert first == {"runs": 2, "finished": 2, "diverged": 0, "out": str(out)}
    stamps = {p: p.stat().st_mtime_ns for p in out.glob("*/summary.json")}
    assert len(stamps) == 2
    assert main(args) == 0  # everything finished: nothing is run again
    assert {p: p.stat().st_mtime_ns for p in out.glob("*/summary.json")} == stamps
    from solver.config import load_config

    assert load_config(out / "run_damping-2" / "config.yaml").pto.damping == [2.0]


def test_grid_only_takes_a_part_of_the_name_or_a_pattern_as_owsc_sweep_does(capsys):
    """--only dual_* (sweep's fnmatch) and --only dual --only wc-4_ (parts, all must match) pick the same
    kind of runs; a pattern is matched on the whole name, so 'wc-4_*' (no run's name starts so) matches none."""
    from solver.cli import main

    def listed(*only):
        args = ["grid", "configs/paper/grid.yaml", "--list"]
        for o in only:
            args += ["--only", o]
        assert main(args) == 0
        return [line.split()[0] for line in capsys.readouterr().out.splitlines()]

    dual = listed("dual_*")
    assert len(dual) == 4 * 6 * 6 * 3 and all(n.startswith("dual_") for n in dual)
    assert listed("dual_wc-4_*") == listed("dual", "wc-4_") == [n for n in dual if n.startswith("dual_wc-4_")]
    assert len(listed("single_*", "*rectangular*")) == 6 * 6
    assert main(["grid", "configs/paper/grid.yaml", "--list", "--only", "wc-4_*"]) == 2
    assert "'--only'" in capsys.readouterr().err
