"""Fluid caught between a turned rectangular flap and its base, with and without the hinge seal.

The paper's flap released from a large angle in still water creeps back upright. Without the seal,
the raised bottom corner leaves a wedge above the base that fills with fluid, and the wedge closes as
the flap returns; with the seal (``flaps.hinge_seal``, the default) the body covers the disc round
the hinge and no wedge opens. Prints, every ``--every-s``, the angle, the fluid particles inside the
wedge region and the largest fluid density excess within R of the hinge, for both layouts.

    python benchmarks/hinge_gap.py --device cpu --dp 0.0075 --angle -0.45 --duration 1.0 --json OUT.json
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from solver.running import output
from solver.bodies import flaps
from solver.config import load_config
from solver.errors import ConfigError, SimulationDiverged
from solver.core.constants import KIND_FLUID
from solver.core.simulator import Simulator
from solver.scene.build import build_scene


def scene(dp: float, angle: float, duration: float, seal: bool, length_m: float):
    return load_config("configs/validation/free_decay.yaml", [
        f"tank.length_m={length_m}", f"flaps.x_m=[{length_m / 2}]", f"sph.dp={dp}", f"flaps.initial_angle_rad={angle}",
        f"run.duration_s={duration}", f"flaps.hinge_seal={'true' if seal else 'false'}"])


def wedge_and_density(sim: Simulator, cfg, theta: float) -> tuple[int, float]:
    """Fluid particles between the flap's bottom face and the base top, and max rho/rho0 - 1 near the hinge."""
    f = cfg.flaps
    pivot = sim.model.body_pivot.numpy()[sim.model.flap_bodies[0]]
    p = sim.particles()
    fluid = p["kind"] == KIND_FLUID
    x, z = p["pos"][fluid, 0] - pivot[0], p["pos"][fluid, 1] - pivot[1]
    body = flaps.to_body_frame(p["pos"][fluid], pivot, theta)  # across the flap (u), along it from the hinge (s)
    u, s = body[:, 0], body[:, 1]
    half = f.thickness_m / 2
    in_wedge = (z > 0) & (s < 0) & (np.abs(u) <= half) & (np.abs(x) <= half)
    near = np.hypot(x, z) <= f.thickness_m
    rho = p["rho"][fluid][near] / sim.model.params.rho0 - 1.0
    return int(in_wedge.sum()), float(rho.max()) if rho.size else 0.0


def run(dp, angle, duration, seal, every, length_m, device):
    cfg = scene(dp, angle, duration, seal, length_m)
    sim = Simulator(build_scene(cfg), device=device)
    rows, diverged = [], None
    t = 0.0
    while t < duration - 1e-9:
        t = min(duration, t + every)
        try:
            sim.advance_to(t)
        except SimulationDiverged as exc:
            diverged = str(exc)
            break
        theta = float(sim.flap_state()["angle_rad"][0, 0])
        n, excess = wedge_and_density(sim, cfg, theta)
        rows.append({"t_s": round(t, 6), "theta_rad": theta,
                     "fluid_in_wedge": n, "max_density_excess_near_hinge": excess})
        print(f"seal={seal} t={t:.3f} theta={rows[-1]['theta_rad']:+.4f} wedge={n:4d} "
              f"max_excess={excess * 100:.2f} %", flush=True)
    return {"hinge_seal": seal, "dp_m": dp, "initial_angle_rad": angle, "particles": int(sim.model.n_per_tank),
            "steps": sim.steps, "wall_time_s": sim.wall_time_s, "device": sim.device_name, "diverged": diverged,
            "series": rows}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--dp", type=float, default=0.0075, help="particle spacing (m)")
    ap.add_argument("--angle", type=float, default=-0.45, help="release angle (rad)")
    ap.add_argument("--duration", type=float, default=1.0, help="simulated time (s)")
    ap.add_argument("--every-s", type=float, default=0.05, help="sampling interval (s)")
    ap.add_argument("--length", type=float, default=2.0, help="tank length (m); the flap sits in the middle")
    ap.add_argument("--seal", choices=["both", "on", "off"], default="both")
    ap.add_argument("--json", help="write the results here")
    a = ap.parse_args(argv)
    seals = {"both": [False, True], "on": [True], "off": [False]}[a.seal]
    try:
        out = [run(a.dp, a.angle, a.duration, s, a.every_s, a.length, a.device) for s in seals]
    except ConfigError as exc:  # a bad --dp, --angle, ... names the config field it set
        ap.error(str(exc))
    for r in out:
        peak = max((row["max_density_excess_near_hinge"] for row in r["series"]), default=float("nan"))
        most = max((row["fluid_in_wedge"] for row in r["series"]), default=0)
        print(json.dumps({"hinge_seal": r["hinge_seal"], "particles": r["particles"], "wall_time_s": round(r["wall_time_s"], 1),
                          "diverged": r["diverged"], "most_fluid_in_wedge": most, "peak_density_excess": peak}))
    if a.json:
        output.write_json(Path(a.json), out)


if __name__ == "__main__":
    main()
