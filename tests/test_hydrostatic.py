"""Still-water tank: hydrostatic pressure, no particle lost, no drift after settling."""

import numpy as np

from solver.running.runner import run_case
from helpers import hydrostatic


def test_hydrostatic_pressure_and_rest(tmp_path):
    cfg = hydrostatic()
    s = run_case(cfg, tmp_path)
    assert not s["diverged"]
    assert s["sim_time_s"] >= 2.0
    # |p - rho g (d - z)| / (rho g d) within 2 % more than 3 dp below the surface, at t = 2 s.
    assert s["pressure_error_max"] < 0.02, s["pressure_error_max"]
    # After the 1 s damped settling no particle moved more than 0.25 dp (measured up to t = 2 s).
    assert s["max_displacement_after_settling_dp"] < 0.25, s["max_displacement_after_settling_dp"]
    # No particle lost: every fluid particle is still inside the tank.
    parts = np.load(tmp_path / "particles_final.npz")
    fluid = parts["kind"] == 0
    assert fluid.sum() == s["fluid_particles"]
    x, z = parts["pos"][fluid, 0], parts["pos"][fluid, 1]
    assert x.min() > 0 and x.max() < cfg.tank.length_m and z.min() > 0 and z.max() < cfg.tank.water_depth_m + 0.02


def test_tank_far_from_origin_behaves_like_tank_at_origin():
    """Float64 positions: the same still tank at x0 = 20 m moves like the one at x0 = 0.

    Over 0.02 s of settled still water particles move about 1e-6 m, below one float32 step at
    20 m (1.9e-6 m): float32 coordinates would freeze or quantise that motion.
    """
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    steps = []
    for x0 in (0.0, 20.0):
        sim = Simulator(build_scene(hydrostatic(f"tank.x0_m={x0}", "settling.duration_s=0.3")), "cpu")
        sim.advance_to(0.3)
        start = sim.particles()["pos"].copy()
        sim.advance_to(0.32)
        parts = sim.particles()
        fluid = parts["kind"] == 0
        steps.append((parts["pos"][fluid] - start[fluid], parts["rho"][fluid]))
    (d0, rho0), (d20, rho20) = steps
    scale = np.linalg.norm(d0, axis=1)
    assert np.median(scale) < 1.9e-6  # the motion really is below float32 resolution at 20 m
    assert np.max(np.abs(d20 - d0)) < 0.05 * np.max(scale)
    assert np.max(np.abs(rho0 - rho20)) < 1e-3


def test_gauges_read_still_water():
    """Both gauge readings of a still tank: the C = 1/2 surface at the depth, the column integral = depth."""
    from solver.flume.gauges import surface_from_colour
    from solver.core.simulator import Simulator
    from solver.scene.build import build_scene

    cfg = hydrostatic("settling.duration_s=0.2", "run.duration_s=0.5")
    sim = Simulator(build_scene(cfg), "cpu")
    d, dp = sim.model.layout.water_depth_m, cfg.sph.dp
    xs = [0.1, 0.2, 0.3]
    for t in (0.0, 0.3):
        if t > 0:
            sim.advance_to(t)
        z, c = sim.gauge_columns(xs)
        for cg in c[0]:
            assert abs(surface_from_colour(z, cg) - d) < 0.2 * dp
            assert abs(np.trapezoid(cg, z) - d) < 0.005 * d
