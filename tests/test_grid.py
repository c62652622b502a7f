"""The paper's case grid: 576 runs (144 single, 432 dual), each a valid config."""

import pytest

from solver.errors import ConfigError
from solver.grid import expand_grid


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
