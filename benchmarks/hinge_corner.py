"""The particles around the wavemaker's hinge in a run's VTK snapshots: how a fluid particle leaves the
tank through the corner where the paddle meets the bed (benchmarks/RESULTS.md, "The flap with
extrapolated walls and the wave scheme").

    owsc run CONFIG --set "run.vtk_times_s=[3.0,3.6,3.9,4.0,4.05]" ... --out RUN
    python benchmarks/hinge_corner.py RUN [HALF_WIDTH_M]

Per snapshot: the fluid particles within HALF_WIDTH_M (default 0.12 m) of the hinge (tank.x0_m and
paddle.hinge_z_m of RUN/config.yaml) and less than 0.06 m above it, the lowest of them and the six nearest the paddle side (x, z in m, pressure in Pa, density in
kg/m^3); the paddle's four lowest particles; and the pressure of the fixed boundary's particles within
0.06 m of the hinge and less than 0.03 m below it (the bed's top layers).
"""

import sys
from pathlib import Path

import numpy as np

from solver.config import load_config
from solver.core.constants import KIND_FLUID, KIND_MOVING, KIND_WALL
from solver.running.vtk import read_particles_vtk


def main(argv=None):
    args = sys.argv[1:] if argv is None else argv
    if not args:
        raise SystemExit(__doc__)
    run, half = Path(args[0]), float(args[1]) if len(args) > 1 else 0.12
    files = sorted(run.glob("vtk/particles_t*.vtk"))
    if not files:
        raise SystemExit(f"hinge_corner: no vtk/particles_t*.vtk in {run} (run with --set run.vtk_times_s=[...])")
    cfg = load_config(run / "config.yaml")
    hinge = np.array([cfg.tank.x0_m, cfg.paddle.hinge_z_m])
    for f in files:
        d = read_particles_vtk(f)
        kind, press, rho = (np.asarray(d[k]) for k in ("kind", "pressure", "density"))
        pos = np.asarray(d["pos"])
        rel = pos - hinge
        near = (np.abs(rel[:, 0]) < half) & (rel[:, 1] < 0.06)
        fl = np.flatnonzero(near & (kind == KIND_FLUID))
        low = fl[np.argmin(pos[fl, 1])]
        print(f"{f.name}: {fl.size} fluid particles near the hinge; lowest at x {pos[low, 0]:.4f}, z {pos[low, 1]:.4f} m")
        for i in fl[np.argsort(pos[fl, 0])][:6]:
            print(f"   fluid   x {pos[i, 0]:8.4f}  z {pos[i, 1]:8.4f}  p {press[i]:6.0f}  rho {rho[i]:7.1f}")
        pad = np.flatnonzero(near & (kind == KIND_MOVING))
        for i in pad[np.argsort(pos[pad, 1])][:4]:
            print(f"   paddle  x {pos[i, 0]:8.4f}  z {pos[i, 1]:8.4f}")
        bed = np.flatnonzero((kind == KIND_WALL) & (np.abs(rel[:, 0]) < 0.06) & (rel[:, 1] > -0.03))
        for i in bed[np.lexsort((pos[bed, 1], pos[bed, 0]))]:
            print(f"   bed     x {pos[i, 0]:8.4f}  z {pos[i, 1]:8.4f}  p {press[i]:6.0f}")


if __name__ == "__main__":
    main()
