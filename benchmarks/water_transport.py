"""Where the water went in a flap run: fluid particles per region at the start and at the end.

    python benchmarks/water_transport.py RUN_DIR [--json OUT.json] [--snapshot checkpoint.npz]

RUN_DIR holds config.yaml and particles_final.npz (any waves run); ``--snapshot`` reads another file
of the run instead, e.g. the checkpoint of a run still going (its time is reported). Regions: paddle side of the first
flap, between/behind the flaps up to the damping zone, the damping zone. Each change is also given as
a mean level change over its region (particles x dp^2 / region length, m). Beside it, the flap's
mean angle over each whole wave period (from timeseries.csv), which a head difference across the flap
pushes over.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

from solver.running import output
from solver.config import load_config
from solver.bodies.flap_power import period_means
from solver.core.constants import CLOCK_T, KIND_FLUID
from solver.running.runner import CHECKPOINT, read_checkpoint
from solver.scene.tank import build_tank
from solver.scene.build import resolve_wave_scene


def final_fluid_x(path: Path, n_per_tank: int) -> tuple[np.ndarray, float | None]:
    """Fluid x (m) of tank 0 from particles_final.npz or a checkpoint, and the checkpoint's time (s)."""
    if path.name == CHECKPOINT:
        snap, _ = read_checkpoint(path.parent)
        # The State arrays are in cell order; particle ids below n_per_tank are tank 0.
        pos, kind, pid = snap["particles.pos"], snap["particles.kind"], snap["particles.pid"]
        own = (pid < n_per_tank) & (kind == KIND_FLUID)
        return pos[own, 0], float(np.atleast_2d(snap["state.clock"])[0, CLOCK_T])  # (3,) before per-tank clocks
    with np.load(path) as d:
        return d["pos"][d["kind"] == KIND_FLUID, 0], None


def regions(run: Path, snapshot: str = "particles_final.npz") -> dict:
    cfg, scene = resolve_wave_scene(load_config(run / "config.yaml"))
    start = build_tank(cfg, scene)
    x0 = start.pos[start.kind == KIND_FLUID, 0]
    x1, t_snap = final_fluid_x(run / snapshot, len(start.pos))
    edges = [0.0, *([scene.flaps_x_m[0]] if scene.flaps_x_m else []), scene.damping_start_x_m, scene.tank_length_m]
    names = (["paddle side of the first flap", "behind the first flap, up to the damping zone"] if scene.flaps_x_m
             else ["ahead of the damping zone"]) + ["damping zone"]
    out = []
    for name, a, b in zip(names, edges[:-1], edges[1:]):
        n0, n1 = int(((x0 >= a) & (x0 < b)).sum()), int(((x1 >= a) & (x1 < b)).sum())
        out.append({"region": name, "x_m": [a, b], "particles_start": n0, "particles_end": n1,
                    "mean_level_change_m": (n1 - n0) * scene.dp_m**2 / (b - a)})
    return {"regions": out, "period_s": scene.period_s, "snapshot": snapshot, "snapshot_time_s": t_snap}


def period_mean_angles(run: Path, period_s: float) -> list[float]:
    try:
        cols = output.read_csv_columns(run / "timeseries.csv", ["t_s", "theta_0_rad"])
    except output.MissingColumns:  # a run without flaps; a broken file still fails loudly
        return []
    t, th = cols["t_s"], cols["theta_0_rad"]
    return period_means(t, th, 0.0, period_s, int(t[-1] // period_s))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("run")
    ap.add_argument("--json")
    ap.add_argument("--snapshot", default="particles_final.npz", help="particle file of the run to compare with the start")
    a = ap.parse_args(argv)
    run = Path(a.run)
    missing = [f for f in ("config.yaml", a.snapshot, "timeseries.csv") if not (run / f).is_file()]
    if missing:
        ap.error(f"RUN {run} lacks {', '.join(missing)} (a waves run folder is needed)")
    res = regions(run, a.snapshot)
    if res["snapshot_time_s"] is not None:
        print(f"snapshot {a.snapshot} at t = {res['snapshot_time_s']:.2f} s")
    res["flap0_mean_angle_per_period_rad"] = period_mean_angles(run, res["period_s"])
    for r in res["regions"]:
        print(f"{r['region']:48s} x {r['x_m'][0]:6.2f}-{r['x_m'][1]:6.2f} m: {r['particles_start']:7d} -> "
              f"{r['particles_end']:7d} particles, mean level {1000 * r['mean_level_change_m']:+6.1f} mm")
    if res["flap0_mean_angle_per_period_rad"]:
        print("flap 0 mean angle per period (rad):", " ".join(f"{v:+.3f}" for v in res["flap0_mean_angle_per_period_rad"]))
    if a.json:
        output.write_json(Path(a.json), res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
