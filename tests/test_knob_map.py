"""The knob map (solver.studies.knob_map) on a tiny dam break (CPU): a failing variant is a named
failure in the table, not numbers; a finished variant is not run again."""

import csv

from solver.studies import knob_map


def read_rows(out):
    with open(out / "results.csv") as f:
        return list(csv.DictReader(f))


def test_failed_variant_is_recorded_by_cause_and_finished_ones_are_skipped(tmp_path, capsys):
    common = ["--case", "dam-break", "--dp", "0.02", "--device", "cpu", "--set", "run.duration_s=0.12"]
    # A density band of 0.01 % is crossed within the first steps: the check must stop the run.
    bad = tmp_path / "bad"
    assert knob_map.main(common + ["--out", str(bad), "--only", "baseline",
                                   "--set", "checks.max_density_deviation=0.0001"]) == 0
    (row,) = read_rows(bad)
    assert row["variant"] == "baseline" and row["diverged"] == "True"
    assert "density" in row["failure"] and row["error_pct"] == "" and float(row["failure_time_s"]) < 0.12

    good = tmp_path / "good"
    assert knob_map.main(common + ["--out", str(good), "--only", "baseline", "verlet"]) == 0
    rows = read_rows(good)
    assert [r["variant"] for r in rows] == ["baseline", "verlet"]
    assert all(r["diverged"] == "False" and float(r["error_pct"]) >= 0 for r in rows)
    capsys.readouterr()
    knob_map.main(common + ["--out", str(good), "--only", "baseline", "verlet"])
    assert "running" not in capsys.readouterr().out  # both finished: nothing is rerun


def test_unknown_variant_is_refused_by_name(tmp_path, capsys):
    import pytest

    with pytest.raises(SystemExit) as exc:
        knob_map.main(["--case", "dam-break", "--out", str(tmp_path), "--only", "cfl-9"])
    assert exc.value.code == 2 and "cfl-9" in capsys.readouterr().err


def test_a_variant_that_is_the_baseline_is_skipped_with_a_note(tmp_path, capsys):
    # The dam break already runs with alpha 0.01 (the solver's default), so "alpha-0.01" is its baseline.
    out = tmp_path / "same"
    assert knob_map.main(["--case", "dam-break", "--dp", "0.02", "--device", "cpu", "--set", "run.duration_s=0.01",
                          "--out", str(out), "--only", "alpha-0.01"]) == 0
    assert "skipped, the same config as the baseline: alpha-0.01" in capsys.readouterr().out
    assert not (out / "alpha-0.01").exists()
