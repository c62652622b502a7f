"""Particle snapshots as legacy VTK unstructured grids of vertex cells (binary), for ParaView and VisIt.

Each file holds the particles as vertices with point data: velocity (vector, m/s), density
(kg/m^3), pressure (Pa), kind (solver.core.constants: 0 fluid, 1 wall, 2 moving wall, 3 hinged flap, 4 excluded
fluid) and tank index.
"""

from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from .output import write_bytes


def particles_vtk_bytes(parts: dict, time_s: float) -> bytes:
    pos = np.asarray(parts["pos"], np.float64)
    n = len(pos)
    buf = io.BytesIO()
    w = buf.write
    w(f"# vtk DataFile Version 3.0\nowsc particles t={time_s:.6f} s\nBINARY\nDATASET UNSTRUCTURED_GRID\n".encode())
    # x along the tank, y = 0, z up: ParaView shows the tank in its x-z plane.
    pts = np.zeros((n, 3), ">f8")
    pts[:, 0], pts[:, 2] = pos[:, 0], pos[:, 1]
    w(f"POINTS {n} double\n".encode())
    w(pts.tobytes())
    w(f"\nCELLS {n} {2 * n}\n".encode())
    verts = np.empty((n, 2), ">i4")
    verts[:, 0] = 1
    verts[:, 1] = np.arange(n)
    w(verts.tobytes())
    w(f"\nCELL_TYPES {n}\n".encode())
    w(np.ones(n, ">i4").tobytes())  # VTK_VERTEX
    w(f"\nPOINT_DATA {n}\n".encode())
    vel = np.zeros((n, 3), ">f4")
    vel[:, 0], vel[:, 2] = parts["vel"][:, 0], parts["vel"][:, 1]
    w(b"VECTORS velocity float\n")
    w(vel.tobytes())
    for name, key, dtype, vtype in (("density", "rho", ">f4", "float"), ("pressure", "pressure", ">f4", "float"),
                                    ("kind", "kind", ">i4", "int"), ("tank", "tank", ">i4", "int")):
        w(f"\nSCALARS {name} {vtype} 1\nLOOKUP_TABLE default\n".encode())
        w(np.asarray(parts[key]).astype(dtype).tobytes())
    w(b"\n")
    return buf.getvalue()


def write_particles_vtk(path: Path, parts: dict, time_s: float) -> None:
    write_bytes(Path(path), particles_vtk_bytes(parts, time_s))


def read_particles_vtk(path: Path) -> dict:
    """Reads back what write_particles_vtk wrote (for tests and quick checks)."""
    data = Path(path).read_bytes()
    out, i = {}, 0

    def line():
        nonlocal i
        j = data.index(b"\n", i)
        s = data[i:j].decode()
        i = j + 1
        return s

    for _ in range(4):
        line()
    n = int(line().split()[1])
    out["pos"] = np.frombuffer(data, ">f8", 3 * n, i).reshape(n, 3)[:, [0, 2]]
    i += 24 * n + 1
    line()
    i += 8 * n + 1
    line()
    i += 4 * n + 1
    line()
    line()
    out["vel"] = np.frombuffer(data, ">f4", 3 * n, i).reshape(n, 3)[:, [0, 2]]
    i += 12 * n + 1
    for name, dt in (("density", ">f4"), ("pressure", ">f4"), ("kind", ">i4"), ("tank", ">i4")):
        line()
        line()
        out[name] = np.frombuffer(data, dt, n, i)
        i += 4 * n + 1
    return out
