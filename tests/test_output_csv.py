"""solver.running.output: a CSV written by write_csv reads back column by column; a missing column is named."""

import numpy as np
import pytest

from solver.running import output
def test_csv_columns_round_trip_and_missing_column_is_named(tmp_path):
    path = tmp_path / "series.csv"
    output.write_csv(path, [{"t_s": 0.1 * k, "theta_0_rad": 0.01 * k} for k in range(5)])
    cols = output.read_csv_columns(path, ["t_s", "theta_0_rad"])
    assert np.allclose(cols["t_s"], 0.1 * np.arange(5)) and np.allclose(cols["theta_0_rad"], 0.01 * np.arange(5))
    with pytest.raises(ValueError, match="energy_0_j"):
        output.read_csv_columns(path, ["t_s", "energy_0_j"])
    assert not list(tmp_path.glob(".*.tmp"))  # the atomic write left no temporary file


def test_json_and_csv_never_hold_a_bare_nan(tmp_path):
    """An undefined number (a fit with too few points) is null in JSON and an empty cell in CSV:
    a bare NaN is not JSON, and strict readers (jq, browsers) refuse the whole file."""
    import json

    import numpy as np

    from solver.running.output import read_csv_columns, write_csv, write_json

    write_json(tmp_path / "s.json", {"a": float("nan"), "b": [1.0, np.float32("inf")], "c": np.array([2.0, np.nan]), "d": 3})

    def refuse(name):
        raise ValueError(f"bare {name} in the JSON")

    assert json.loads((tmp_path / "s.json").read_text(), parse_constant=refuse) == {"a": None, "b": [1.0, None],
                                                                                 "c": [2.0, None], "d": 3}
    write_csv(tmp_path / "t.csv", [{"x": 1.5, "y": float("nan")}, {"x": np.float64("-inf"), "y": 2}])
    assert (tmp_path / "t.csv").read_text().splitlines() == ["x,y", "1.5,", ",2"]
    back = read_csv_columns(tmp_path / "t.csv", ["x", "y"])
    assert back["x"][0] == 1.5 and np.isnan(back["x"][1]) and np.isnan(back["y"][0]) and back["y"][1] == 2
