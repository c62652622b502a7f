"""Wall time per phase of the symplectic step (solver.core.step), launched one by one on the bench scene.

    python benchmarks/phase_profile.py [--device cpu] [--particles 20000] [--steps 30] [--set KEY=VALUE ...]

For the CPU, where `owsc bench --profile` (CUDA kernel timers) does not apply: each phase function is
timed around its launches (Warp's CPU launches are synchronous).
"""

import argparse
import time

import warp as wp

from solver.core import step as st
from solver.core.kernels import bodies as kb
from solver.core.simulator import Simulator
from solver.running.bench import bench_config
from solver.running.warp_log import set_warp_log_level
from solver.scene.build import build_scene


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--particles", type=int, default=20000)
    ap.add_argument("--steps", type=int, default=30)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="config override, as for owsc run")
    a = ap.parse_args()
    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    sim = Simulator(build_scene(bench_config(a.particles, a.set)), a.device)
    sim.advance_steps(32)
    m, s, c, ws = sim.model, sim.state, sim.control, sim.ws
    pa, pb = s.particles, ws.alt
    lagged = st.gradient_in_force_pass(m)
    phases = [("sort", lambda: st.sort_particles(m, pa, pb, ws, s, carry_gradient=lagged)),
              ("density gradient", lambda: None if lagged else st.density_gradient(m, pb, ws)),
              ("wall pressure", lambda: st.wall_pressure(m, pb, ws)),
              ("forces, first pass", lambda: st.forces(m, pb, ws, with_shift_terms=False, reduce_dt=True, first_pass=True)),
              ("time step", lambda: st.time_step(m, s, ws, pb)),
              ("bodies", lambda: st.bodies(m, s, c, ws, pb, 0.5, kb.STAGE_PREDICT)),
              ("predictor", lambda: st.predictor(m, s, ws, pb)),
              ("wall pressure", lambda: st.wall_pressure(m, pb, ws)),
              ("forces, second pass", lambda: st.forces(m, pb, ws, with_shift_terms=True, reduce_dt=False)),
              ("bodies", lambda: st.bodies(m, s, c, ws, pb, 1.0, kb.STAGE_CORRECT)),
              ("corrector", lambda: st.corrector(m, s, ws, pb, pa)),
              ("clock", lambda: st.advance_clock(m, s))]
    spent = {}
    for _ in range(a.steps):
        for name, run in phases:
            t0 = time.perf_counter()
            run()
            wp.synchronize_device(m.device)
            spent[name] = spent.get(name, 0.0) + time.perf_counter() - t0
    total = sum(spent.values())
    print(f"{m.n} particles on {sim.device_name}, {a.steps} steps")
    for name, t in spent.items():
        print(f"{name:>20} {1000 * t / a.steps:8.2f} ms/step {100 * t / total:6.1f} %")
    print(f"{'total':>20} {1000 * total / a.steps:8.2f} ms/step, {m.n * a.steps / total:.3g} particle-steps/s")


if __name__ == "__main__":
    main()
