"""VTK particle snapshots: written at the requested interval, complete, and faithful to the state."""

import numpy as np

from solver.config import load_config
from solver.running.runner import run_case
from solver.running.vtk import read_particles_vtk


def test_vtk_snapshots_round_trip(tmp_path):
    cfg = load_config("configs/validation/dam_break.yaml", ["sph.dp=0.02", "run.duration_s=0.04",
                                                            "run.output_interval_s=0.01", "run.vtk_interval_s=0.02",
                                                            "run.progress=false"])
    run_case(cfg, tmp_path)
    files = sorted((tmp_path / "vtk").glob("particles_*.vtk"))
    assert [f.name for f in files] == ["particles_00000.vtk", "particles_00001.vtk", "particles_00002.vtk"]
    assert not list((tmp_path / "vtk").glob(".*.tmp"))
    last = read_particles_vtk(files[-1])
    final = np.load(tmp_path / "particles_final.npz")
    np.testing.assert_allclose(last["pos"], final["pos"])
    np.testing.assert_allclose(last["vel"], final["vel"], rtol=1e-6)
    np.testing.assert_array_equal(last["kind"], final["kind"])
    np.testing.assert_allclose(last["density"], final["rho"])
    np.testing.assert_allclose(last["pressure"], final["pressure"], rtol=1e-5, atol=1e-2)
    assert files[0].read_bytes().startswith(b"# vtk DataFile Version 3.0")


def test_vtk_at_chosen_times_adds_no_rows(tmp_path):
    import csv

    cfg = load_config("configs/validation/dam_break.yaml", ["sph.dp=0.02", "run.duration_s=0.04",
                                                            "run.output_interval_s=0.01", "run.vtk_times_s=[0.013, 0.04]",
                                                            "run.progress=false"])
    run_case(cfg, tmp_path)
    names = sorted(f.name for f in (tmp_path / "vtk").glob("particles_*.vtk"))
    assert names == ["particles_t0.0130.vtk", "particles_t0.0400.vtk"]
    with open(tmp_path / "timeseries.csv") as fh:
        times = [float(r["t_s"]) for r in csv.DictReader(fh)]
    assert times == [0.0, 0.01, 0.02, 0.03, 0.04]
    last = read_particles_vtk(tmp_path / "vtk" / "particles_t0.0400.vtk")
    np.testing.assert_allclose(last["pos"], np.load(tmp_path / "particles_final.npz")["pos"])
