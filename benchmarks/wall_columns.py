"""How far the free surface moves in each column next to a wall, from a run's VTK snapshots.

    python benchmarks/wall_columns.py RUN_DIR   (a standing-wave run with --set run.vtk_interval_s=0.02)

Bins the fluid by columns of dp, takes each column's top particle (+ dp/2) as its surface, and
prints, for the columns next to the left wall, the standard deviation of the surface over time
relative to that of column 10, each divided by the mode shape cos(k x): 1 where the surface moves as
linear theory's standing wave, < 1 where the wall holds it (benchmarks/RESULTS.md, "The contact line").
"""

import glob
import math
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from solver import load_config  # noqa: E402
from solver.running.vtk import read_particles_vtk  # noqa: E402


def main(run_dir: str):
    cfg = load_config(Path(run_dir) / "config.yaml")
    dp, depth, length = cfg.sph.dp, cfg.tank.water_depth_m, cfg.tank.length_m
    files = sorted(glob.glob(str(Path(run_dir) / "vtk" / "particles_*.vtk")))
    nb = int(round(length / dp))
    xc = cfg.tank.x0_m + (np.arange(nb) + 0.5) * dp
    surface = []
    for f in files:
        p = read_particles_vtk(Path(f))
        fluid = p["pos"][p["kind"] == 0]
        col = np.clip(((fluid[:, 0] - cfg.tank.x0_m) / dp).astype(int), 0, nb - 1)
        top = np.full(nb, -np.inf)
        np.maximum.at(top, col, fluid[:, 1])
        surface.append(top + dp / 2 - depth)
    eta = np.array(surface)
    eta -= eta[0]
    k = cfg.standing_wave.mode * math.pi / length
    ref = eta[:, 10].std() / math.cos(k * (xc[10] - cfg.tank.x0_m))
    print(f"{len(files)} snapshots; surface motion / mode shape, relative to column 10:")
    for j in range(6):
        print(f"  column {j} (x = {xc[j]:.4f} m): {eta[:, j].std() / math.cos(k * (xc[j] - cfg.tank.x0_m)) / ref:.3f}")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: python benchmarks/wall_columns.py RUN_DIR")
    main(sys.argv[1])
