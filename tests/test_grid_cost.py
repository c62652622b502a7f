"""The grid's cost projection (solver.studies.grid_cost): batches as the sweep groups them, steps that
follow the time step's sound bound, one calibration per empty tank, and its bad input."""

import pytest

from solver.studies import grid_cost

TINY_GRID = "configs/tiny/grid.yaml"
TINY_SINGLE = "configs/tiny/single_flap.yaml", ("flaps.count=1", "run.duration_s=0.9", "pto.damping=0.5")


def _project(**kw):
    return grid_cost.project(TINY_GRID, reference=TINY_SINGLE, reference_particles=1000, reference_steps=500,
                             reference_tank_s=2.0, reference_calibration_run_s=3.0, **kw)


def test_batches_are_the_layouts_and_the_reference_projects_to_itself():
    rows = _project()
    assert [r["batch"] for r in rows] == ["single", "dual"] and [r["cases"] for r in rows] == [2, 2]
    single, dual = rows
    assert single["steps_estimated"] == 500  # the reference case's own measured steps
    assert single["tank_gpu_s"] == pytest.approx(2.0 * single["particles_per_tank"] / 1000)
    assert single["cases_gpu_s"] == pytest.approx(2 * single["tank_gpu_s"])
    assert single["calibration_gpu_s"] is None and dual["calibration_gpu_s"] is None  # 0.9 s: too short to calibrate
    assert dual["particles_per_tank"] > single["particles_per_tank"]  # the second flap's longer tank


def test_steps_follow_the_cfl_and_shapes_share_a_calibration(tmp_path):
    assert _project(cfl=0.4)[0]["steps_estimated"] == pytest.approx(_project(cfl=0.2)[0]["steps_estimated"] / 2, abs=1)
    grid = tmp_path / "grid.yaml"  # 6 s runs: long enough to calibrate (the 0.9 s of the tiny grid is not)
    grid.write_text(f"base: {TINY_SINGLE[0]}\naxes:\n  pto.damping: [0.5]\n  flaps.shape: [rectangular, diamond]\n"
                    "layouts:\n  single:\n    flaps.count: 1\n    run.duration_s: 6\n"
                    "  dual:\n    flaps.count: 2\n    flaps.spacing_wavelengths: 0.5\n    run.duration_s: 6\n")
    rows = grid_cost.project(str(grid), reference=TINY_SINGLE, reference_particles=1000, reference_steps=500,
                             reference_tank_s=2.0, reference_calibration_run_s=3.0)
    paid = {r["batch"]: r["calibration_gpu_s"] > 0 for r in rows}
    assert sorted(paid.values()) == [False, False, True, True]
    for layout in ("single", "dual"):  # the first shape of each layout calibrates its empty tank; the other reuses it
        assert [paid[b] for b in paid if b.startswith(layout)] == [True, False]
    single = next(r for r in rows if paid[r["batch"]] and r["batch"].startswith("single"))
    # two runs of the empty tank at 3 s a reference run: its particles are about the flapped tank's (the flap's
    # particles take the water's place on the lattice), its steps the same
    full_tank = 2 * 3.0 * single["particles_per_tank"] * single["steps_estimated"] / (1000 * 500)
    assert single["calibration_gpu_s"] == pytest.approx(full_tank, rel=0.05)
    # the dual's empty tank is the single's but longer (a sibling): it starts from the single's factor, one run
    dual = next(r for r in rows if paid[r["batch"]] and r["batch"].startswith("dual"))
    one_run = 3.0 * dual["particles_per_tank"] * dual["steps_estimated"] / (1000 * 500)
    assert dual["calibration_gpu_s"] == pytest.approx(one_run, rel=0.05)
    both = grid_cost.project(str(grid), reference=TINY_SINGLE, reference_particles=1000, reference_steps=500,
                             reference_tank_s=2.0, reference_calibration_run_s=3.0, sibling_calibration_runs=2)
    assert [r["calibration_gpu_s"] for r in both][2] == pytest.approx(2 * dual["calibration_gpu_s"])


def test_overrides_apply_to_every_case():
    """--set on top of every case, as owsc sweep's: a finer dp lays out more particles a tank and takes
    more steps (the sound bound h / c0 shrinks with dp)."""
    coarse, fine = _project(), _project(overrides=["sph.dp=0.015"])
    for f, c in zip(fine, coarse):
        assert c["particles_per_tank"] < f["particles_per_tank"] and c["steps_estimated"] < f["steps_estimated"]


def test_a_sweep_table_against_the_projection(tmp_path, capsys):
    """--table: the cases a sweep table holds are done (their measured seconds against this projection),
    the others left, with a calibration only for a layout none of whose cases is done."""
    grid = tmp_path / "grid.yaml"  # as above (6 s runs, single + dual, two shapes) with two dampings
    grid.write_text(f"base: {TINY_SINGLE[0]}\naxes:\n  pto.damping: [0.5, 2.0]\n  flaps.shape: [rectangular, diamond]\n"
                    "layouts:\n  single:\n    flaps.count: 1\n    run.duration_s: 6\n"
                    "  dual:\n    flaps.count: 2\n    flaps.spacing_wavelengths: 0.5\n    run.duration_s: 6\n")
    names = [r["batch"] for r in grid_cost.project(str(grid), calibration_runs=0, reference=TINY_SINGLE)]
    assert names == ["single_shape-rectangular", "single_shape-diamond", "dual_shape-rectangular", "dual_shape-diamond"]
    table = tmp_path / "results.csv"  # the diamond single flap's two cases, 10 and 12 s a tank
    table.write_text('"case","wall_time_per_tank_s","diverged"\n"single_damping-0.5_shape-diamond",10.0,false\n'
                     '"single_damping-2_shape-diamond",12.0,true\n')
    kw = dict(reference=TINY_SINGLE, reference_particles=1000, reference_steps=500, reference_tank_s=2.0,
              reference_calibration_run_s=3.0)
    plain = {r["batch"]: r for r in grid_cost.project(str(grid), **kw)}
    rows = {r["batch"]: r for r in grid_cost.project(str(grid), done=grid_cost.table_times(table), **kw)}
    diamond, rectangular = rows["single_shape-diamond"], rows["single_shape-rectangular"]
    assert diamond["cases_done"] == 2 and diamond["done_gpu_s"] == pytest.approx(22.0)
    assert diamond["done_projected_gpu_s"] == pytest.approx(2 * diamond["tank_gpu_s"]) and diamond["left_gpu_s"] == 0
    # the rectangular single flap is left, and its calibration (the diamond's too) is made already
    assert rectangular["cases_done"] == 0 and rectangular["left_gpu_s"] == pytest.approx(2 * rectangular["tank_gpu_s"])
    dual = rows["dual_shape-rectangular"]  # the dual layout: nothing done, its calibration still to make
    assert dual["left_gpu_s"] == pytest.approx(2 * dual["tank_gpu_s"] + plain["dual_shape-rectangular"]["calibration_gpu_s"])
    assert grid_cost.main([str(grid), "--table", str(table)]) == 0
    out = capsys.readouterr().out
    assert "2 of 8 cases done in 0.01 GPU-hours measured" in out
    # the batch's own line gives its measured time a tank (10 and 12 s: 11) and its ratio to the projection
    line = next(x for x in out.splitlines() if x.startswith("single_shape-diamond "))
    projected = next(r for r in grid_cost.project(str(grid)) if r["batch"] == "single_shape-diamond")["tank_gpu_s"]
    assert f"measured  11.00 s ({11.0 / projected:.3f}), 2 done, 1 diverged" in line  # main's: the default reference
    assert "measured" not in next(x for x in out.splitlines() if x.startswith("single_shape-rectangular "))
    assert "1 of the 2 done diverged (owsc sweep --retry-diverged runs them again): single_damping-2_shape-diamond" in out
    assert " steps (" not in line  # a table written before steps_per_tank: no step count to set beside the estimate

    # A table with steps_per_tank: the batch's mean steps a tank against the estimate, over its healthy tanks
    # (900; the diverged tank's 1,100 stop at its divergence, so they are left out).
    table.write_text('"case","wall_time_per_tank_s","diverged","steps_per_tank"\n'
                     '"single_damping-0.5_shape-diamond",10.0,false,900\n"single_damping-2_shape-diamond",12.0,true,1100\n')
    assert grid_cost.main([str(grid), "--table", str(table)]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("single_shape-diamond "))
    estimated = next(r for r in grid_cost.project(str(grid)) if r["batch"] == "single_shape-diamond")["steps_estimated"]
    assert line.endswith(f"2 done, 1 diverged, 900 steps ({900 / estimated:.3f})"), line  # no time a step: the
    # batch's time a tank takes in the diverged tank's, which stopped early

    # All healthy: the time a step against the projection's is the time ratio over the steps ratio.
    table.write_text('"case","wall_time_per_tank_s","diverged","steps_per_tank"\n'
                     '"single_damping-0.5_shape-diamond",10.0,false,900\n"single_damping-2_shape-diamond",12.0,false,1100\n')
    assert grid_cost.main([str(grid), "--table", str(table)]) == 0
    line = next(x for x in capsys.readouterr().out.splitlines() if x.startswith("single_shape-diamond "))
    assert line.endswith(f"2 done, 1,000 steps ({1000 / estimated:.3f}), a step {(11.0 / projected) / (1000 / estimated):.3f}"), line


def test_a_cached_calibration_is_not_left_and_the_others_are_named(tmp_path, capsys):
    """--cache-dir: a calibration the sweep's cache holds is not counted in what is left; the layouts whose
    calibration is still to make are named."""
    from solver import load_config
    from solver.running.calibration import result_path

    grid = tmp_path / "grid.yaml"  # single and dual, one shape, 6 s runs: two calibrations
    grid.write_text(f"base: {TINY_SINGLE[0]}\naxes:\n  pto.damping: [0.5, 2.0]\n"
                    "layouts:\n  single:\n    flaps.count: 1\n    run.duration_s: 6\n"
                    "  dual:\n    flaps.count: 2\n    flaps.spacing_wavelengths: 0.5\n    run.duration_s: 6\n")
    table = tmp_path / "results.csv"  # one single case done: the single layout's calibration is made
    table.write_text('"case","wall_time_per_tank_s","diverged"\n"single_damping-0.5",10.0,false\n')
    _, (dual, _) = grid_cost.grid_batches(str(grid)).items()  # the dual layout's batch key
    key = grid_cost.calibration_work(load_config(dual[0], list(dual[1])))[0]
    kw = dict(reference=TINY_SINGLE, done=grid_cost.table_times(table))
    before = {r["batch"]: r for r in grid_cost.project(str(grid), cache_dir=tmp_path / "cache", **kw)}
    assert before["dual"]["left_gpu_s"] > 2 * before["dual"]["tank_gpu_s"] and not before["dual"]["calibration_cached"]
    assert before["dual"]["calibration_left"] and not before["single"]["calibration_left"]
    # what is left apart: the cases, and the calibration (the summary's grid total takes the cases alone)
    assert before["dual"]["left_calibration_gpu_s"] == pytest.approx(before["dual"]["calibration_gpu_s"])
    assert before["dual"]["calibration_gpu_s"] > 0
    assert before["dual"]["left_cases_gpu_s"] == pytest.approx(2 * before["dual"]["tank_gpu_s"])
    assert grid_cost.main([str(grid), "--table", str(table), "--cache-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "calibrations still to make for the cases left, by " + str(tmp_path) + ": 1 (dual)" in out
    assert "GPU-hours of cases for the grid; and 1 calibration, " in out
    path = result_path(key, tmp_path / "cache")
    path.parent.mkdir(parents=True)
    path.write_text("{}")
    after = {r["batch"]: r for r in grid_cost.project(str(grid), cache_dir=tmp_path / "cache", **kw)}
    assert after["dual"]["calibration_cached"] and not after["dual"]["calibration_left"]
    assert after["dual"]["left_gpu_s"] == pytest.approx(2 * after["dual"]["tank_gpu_s"])
    assert after["single"]["left_gpu_s"] == pytest.approx(before["single"]["left_gpu_s"])  # made by its done case
    assert after["dual"]["left_calibration_gpu_s"] == 0
    assert grid_cost.main([str(grid), "--table", str(table), "--cache-dir", str(tmp_path / "cache")]) == 0
    out = capsys.readouterr().out
    assert "calibrations still to make for the cases left, by " + str(tmp_path / "cache") + ": 0\n" in out
    assert "GPU-hours of cases for the grid; no calibration left" in out
    with pytest.raises(SystemExit):
        grid_cost.main([str(grid), "--table", str(table), "--cache-dir", str(tmp_path / "nowhere")])
    assert "--cache-dir: no such folder" in capsys.readouterr().err
    with pytest.raises(SystemExit):  # CACHE/calibration itself, passed for CACHE: an error, not "none cached"
        grid_cost.main([str(grid), "--table", str(table), "--cache-dir", str(path.parent)])
    err = capsys.readouterr().err
    assert "holds calibrations (KEY.json) but no calibration/ folder" in err and str(tmp_path / "cache") in err
    # a folder of other .json files (a sweep's sweep.json) is a cache with none cached, not that mistake
    (tmp_path / "sweep.json").write_text("{}")
    assert grid_cost.main([str(grid), "--table", str(table), "--cache-dir", str(tmp_path)]) == 0


def test_a_table_from_two_cards_gets_a_ratio_for_each(tmp_path, capsys):
    """A grid run in pieces on two kinds of card: the measured / projected ratio is given card by card."""
    table = tmp_path / "results.csv"  # the tiny grid's two single cases, one on each card, 3 and 1 s a tank
    table.write_text('"case","wall_time_per_tank_s","device","diverged"\n'
                     '"single_damping-0.5","3.0","card A",false\n"single_damping-2","1.0","card B",false\n')
    assert sorted(grid_cost.table_times(table)) == ["single_damping-0.5", "single_damping-2"]
    rows = grid_cost.project(TINY_GRID, calibration_runs=0)
    tank_s = rows[0]["tank_gpu_s"]
    assert grid_cost.main([TINY_GRID, "--table", str(table)]) == 0
    out = capsys.readouterr().out
    assert f"on card A: 1 cases, 0.00 GPU-hours measured, 0.00 projected: measured / projected = {3.0 / tank_s:.3f}" in out
    assert f"on card B: 1 cases, 0.00 GPU-hours measured, 0.00 projected: measured / projected = {1.0 / tank_s:.3f}" in out


@pytest.mark.parametrize("args, field", [(["--cfl", "0"], "--cfl"), (["--cfl", "nan"], "--cfl"),
                                         (["--calibration-runs", "-1"], "--calibration-runs"),
                                         (["--set", "sph.bogus=1"], "'sph.bogus': unknown key"),
                                         (["--table", "missing.parquet"], "--table: no such file"),
                                         (["--cache-dir", "."], "--cache-dir: needs --table"),
                                         ([], "does not exist")])
def test_bad_arguments_name_the_field(args, field, capsys, tmp_path):
    grid = TINY_GRID if args else str(tmp_path / "missing.yaml")
    with pytest.raises(SystemExit):
        grid_cost.main([grid] + args)
    assert field in capsys.readouterr().err
