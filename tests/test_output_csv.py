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
