"""benchmarks/compare_tables.py: two sweep tables case by case (errors, time ratio, bit-for-bit identity)."""

import importlib.util
from pathlib import Path

import pytest

pa = pytest.importorskip("pyarrow")
import pyarrow.parquet as pq  # noqa: E402

from agents.sweep import schema  # noqa: E402

_spec = importlib.util.spec_from_file_location("compare_tables", Path(__file__).parents[1] / "benchmarks/compare_tables.py")
compare_tables = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(compare_tables)


def _row(case, power, seconds, diverged=False):
    """A sweep-table row (every column of the schema) with the columns the comparison reads set."""
    return {**dict.fromkeys(schema(1).names), "case": case, "power_total_w": power, "power_0_w": power,
            "power_1_w": None, "angle_amplitude_0_rad": 0.4, "power_clean_total_w": None, "excluded_particles": None,
            "wall_time_per_tank_s": seconds, "diverged": diverged, "divergence": "density band" if diverged else None}


def test_errors_and_time_ratio_against_the_base():
    base = [_row("a", 10.0, 20.0), _row("b", 5.0, 20.0), _row("only_base", 1.0, 1.0)]
    other = [_row("a", 10.5, 16.0), _row("b", 4.9, 16.0)]
    lines, s = compare_tables.compare(base, other)
    assert s["cases"] == 2 and s["max_abs_error_pct"] == pytest.approx(5.0)
    assert s["mean_time_ratio"] == pytest.approx(0.8) and not s["identical"]
    assert "+5.00 %" in lines[2] and "-2.00 %" in lines[3]


def test_identical_tables_and_a_diverged_row(tmp_path, capsys):
    rows = [_row("a", 10.0, 20.0), _row("b", 5.0, 20.0)]
    assert compare_tables.compare(rows, rows)[1]["identical"]
    lines, s = compare_tables.compare(rows, [_row("a", 10.0, 20.0), _row("b", None, 20.0, diverged=True)])
    assert not s["identical"] and "density band" in lines[3]
    for name, table in (("base", rows), ("other", [_row("c", 1.0, 1.0)])):
        pq.write_table(pa.Table.from_pylist(table), tmp_path / f"{name}.parquet")
    assert compare_tables.main([str(tmp_path / "base.parquet"), str(tmp_path / "other.parquet")]) == 2
    assert "no case is in both tables" in capsys.readouterr().err
