"""Velocity and vorticity around the flaps from a particle snapshot (the paper's Figs. 7, 17, 22).

    python benchmarks/plot_fields.py SNAPSHOT OUT.png [--x0 X --x1 X] [--cell DX]

SNAPSHOT is a run's particles_final.npz or one of its vtk/particles_NNNNN.vtk files. Fluid particle
velocities are averaged onto a square grid (cell = dp by default, from the run's summary.json when it
sits beside the snapshot, times 1.5), vorticity is dv_z/dx - dv_x/dz by central differences on that grid; empty
cells are blank. Boundary particles (walls, flaps) are drawn in grey.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from solver.core.constants import KIND_FLUID
from solver.running import output
from solver.running.vtk import read_particles_vtk


def load(path: Path) -> dict:
    if path.suffix == ".vtk":
        return read_particles_vtk(path)
    with np.load(path) as d:
        return {k: d[k] for k in d.files}


def grid_fields(pos: np.ndarray, vel: np.ndarray, x0: float, x1: float, z0: float, z1: float, cell: float):
    """Cell-averaged velocity (nz, nx, 2) and vorticity (nz, nx) of the particles inside the window."""
    nx, nz = int(np.ceil((x1 - x0) / cell)), int(np.ceil((z1 - z0) / cell))
    ix = np.floor((pos[:, 0] - x0) / cell).astype(int)
    iz = np.floor((pos[:, 1] - z0) / cell).astype(int)
    ok = (ix >= 0) & (ix < nx) & (iz >= 0) & (iz < nz)
    count = np.zeros((nz, nx))
    vsum = np.zeros((nz, nx, 2))
    np.add.at(count, (iz[ok], ix[ok]), 1.0)
    np.add.at(vsum, (iz[ok], ix[ok]), vel[ok])
    with np.errstate(invalid="ignore", divide="ignore"):
        v = vsum / count[..., None]
    v[count == 0] = np.nan
    dvz_dx = np.gradient(v[..., 1], cell, axis=1)
    dvx_dz = np.gradient(v[..., 0], cell, axis=0)
    return v, dvz_dx - dvx_dz


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("snapshot")
    ap.add_argument("out")
    ap.add_argument("--x0", type=float, help="window start (m, absolute); default: 0.6 L before the first flap")
    ap.add_argument("--x1", type=float, help="window end; default: 0.6 L after the last flap")
    ap.add_argument("--cell", type=float, help="grid cell (m); default: 1.5 dp of the run")
    a = ap.parse_args(argv)
    snap = Path(a.snapshot)
    parts = load(snap)
    summary_path = snap.parent / "summary.json" if snap.suffix == ".npz" else snap.parent.parent / "summary.json"
    summary = json.loads(summary_path.read_text()) if summary_path.is_file() else {}
    sc = summary.get("wave_scene") or {}
    cell = a.cell or 1.5 * (sc.get("dp_m") or 0.01)  # 1.5 dp: few empty cells in a particle lattice
    flaps_x = sc.get("flaps_x_m") or []
    lam = sc.get("wavelength_m", 1.0)
    x0 = a.x0 if a.x0 is not None else (min(flaps_x) - 0.6 * lam if flaps_x else float(parts["pos"][:, 0].min()))
    x1 = a.x1 if a.x1 is not None else (max(flaps_x) + 0.6 * lam if flaps_x else float(parts["pos"][:, 0].max()))
    fluid = parts["kind"] == KIND_FLUID
    if "tank" in parts:
        fluid &= parts["tank"] == 0
    pos, vel = parts["pos"][fluid], parts["vel"][fluid]
    z1 = float(pos[:, 1].max()) + 2 * cell
    v, vort = grid_fields(pos, vel, x0, x1, 0.0, z1, cell)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    solid = (parts["kind"] != KIND_FLUID) & (parts["pos"][:, 0] >= x0) & (parts["pos"][:, 0] <= x1) & (parts["pos"][:, 1] >= 0)
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5), sharex=True)
    ext = (x0, x0 + v.shape[1] * cell, 0.0, v.shape[0] * cell)
    speed = np.linalg.norm(v, axis=2)
    im0 = axes[0].imshow(speed, origin="lower", extent=ext, cmap="viridis", aspect="equal")
    step = max(1, v.shape[1] // 60)
    zz, xx = np.mgrid[0:v.shape[0]:step, 0:v.shape[1]:step]
    axes[0].quiver(x0 + (xx + 0.5) * cell, (zz + 0.5) * cell, v[::step, ::step, 0], v[::step, ::step, 1], color="w",
                   scale=None, width=0.002)
    lim = np.nanpercentile(np.abs(vort), 99) or 1.0
    im1 = axes[1].imshow(vort, origin="lower", extent=ext, cmap="RdBu_r", vmin=-lim, vmax=lim, aspect="equal")
    for ax, im, label in ((axes[0], im0, "|v| (m/s)"), (axes[1], im1, "vorticity (1/s)")):
        ax.scatter(parts["pos"][solid, 0], parts["pos"][solid, 1], s=0.3, c="0.5")
        fig.colorbar(im, ax=ax, label=label, shrink=0.8)
        ax.set_ylabel("z (m)")
    axes[1].set_xlabel("x (m)")
    t = summary.get("sim_time_s")
    axes[0].set_title(f"{snap.name}" + (f", t = {t:.2f} s" if t is not None and snap.suffix == '.npz' else ""), fontsize=9)
    output.write_png(Path(a.out), fig)
    return 0


if __name__ == "__main__":
    sys.exit(main())
