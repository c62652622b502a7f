"""Simulator API: exact end times, batched tanks, save/restore, prescribed wall motion, Verlet."""

import math

import numpy as np
import pytest

from solver.core.simulator import Simulator
from solver.scene.build import build_scene
from helpers import dam_break

SMALL = ["sph.dp=0.02", "run.duration_s=0.1"]


def test_advance_hits_end_times_exactly():
    sim = Simulator(build_scene(dam_break(*SMALL)), "cpu")
    for t in (0.0123, 0.02, 0.0371):
        sim.advance_to(t)
        assert sim.time_s == t


def test_batched_tanks_match_a_single_tank():
    one = Simulator(build_scene(dam_break(*SMALL)), "cpu")
    two = Simulator(build_scene(dam_break(*SMALL, "run.tanks=2")), "cpu")
    one.advance_to(0.05)
    two.advance_to(0.05)
    assert one.steps == two.steps
    p1, p2 = one.particles(), two.particles()
    n = one.model.n
    assert two.model.n == 2 * n
    for tank in (0, 1):
        sl = slice(tank * n, (tank + 1) * n)
        assert np.all(p2["tank"][sl] == tank)
        np.testing.assert_allclose(p2["pos"][sl], p1["pos"], atol=1e-9)
        np.testing.assert_allclose(p2["rho"][sl], p1["rho"], atol=1e-4)


def test_save_and_restore_reproduce_the_run():
    sim = Simulator(build_scene(dam_break(*SMALL)), "cpu")
    sim.advance_to(0.02)
    snap = sim.save_state()
    sim.advance_to(0.04)
    first = sim.particles()
    sim.load_state(snap)
    assert sim.time_s == pytest.approx(0.02)
    sim.advance_to(0.04)
    second = sim.particles()
    np.testing.assert_array_equal(first["pos"], second["pos"])
    np.testing.assert_array_equal(first["rho"], second["rho"])


def test_piston_wall_follows_its_prescribed_motion():
    amp, period = 0.02, 0.5
    cfg = dam_break(*SMALL, "paddle.kind=piston", f"paddle.amplitude={amp}", f"paddle.period_s={period}",
                    "paddle.ramp_s=0.0")
    sim = Simulator(build_scene(cfg), "cpu")
    rest = sim.particles()["pos"].copy()
    moving = sim.particles()["kind"] == 2
    assert moving.sum() > 0
    for t in (0.03, 0.07, 0.1):
        sim.advance_to(t)
        parts = sim.particles()
        expected_dx = amp * math.sin(2 * math.pi * t / period)
        np.testing.assert_allclose(parts["pos"][moving, 0] - rest[moving, 0], expected_dx, atol=1e-9)
        np.testing.assert_allclose(parts["pos"][moving, 1], rest[moving, 1], atol=1e-12)
        np.testing.assert_allclose(parts["vel"][moving, 0], amp * 2 * math.pi / period * math.cos(2 * math.pi * t / period), rtol=1e-4)
        # The fluid stays in front of the moving wall.
        fluid = parts["kind"] == 0
        assert parts["pos"][fluid, 0].min() > expected_dx


def test_flap_wall_rotates_about_its_hinge():
    amp = 0.1
    cfg = dam_break(*SMALL, "paddle.kind=flap", f"paddle.amplitude={amp}", "paddle.period_s=0.4",
                    "paddle.hinge_z_m=0.05")
    sim = Simulator(build_scene(cfg), "cpu")
    rest = sim.particles()["pos"].copy()
    moving = sim.particles()["kind"] == 2
    sim.advance_to(0.1)
    parts = sim.particles()
    theta = amp * math.sin(2 * math.pi * 0.1 / 0.4)
    rel = rest[moving] - np.array([0.0, 0.05])
    expect = np.column_stack([rel[:, 0] * math.cos(theta) + rel[:, 1] * math.sin(theta),
                              -rel[:, 0] * math.sin(theta) + rel[:, 1] * math.cos(theta)]) + np.array([0.0, 0.05])
    np.testing.assert_allclose(parts["pos"][moving], expect, atol=1e-9)
    # Distances to the hinge are preserved (rigid rotation).
    np.testing.assert_allclose(np.linalg.norm(parts["pos"][moving] - [0.0, 0.05], axis=1), np.linalg.norm(rel, axis=1), atol=1e-9)


def test_verlet_and_symplectic_agree_on_the_early_collapse():
    fronts = {}
    for integ in ("symplectic", "verlet"):
        sim = Simulator(build_scene(dam_break(*SMALL, f"sph.integrator={integ}")), "cpu")
        sim.advance_to(0.1)
        parts = sim.particles()
        fronts[integ] = parts["pos"][parts["kind"] == 0, 0].max()
    assert fronts["verlet"] == pytest.approx(fronts["symplectic"], rel=0.05)


def test_cpu_threads_split_the_passes_without_changing_a_bit():
    """run.cpu_threads splits the neighbour passes into chunks launched at once (solver.core.launch); the
    chunks write disjoint particles and time-step slots, so any thread count gives the same numbers. Two
    tanks of ~6,000 particles in three chunks: a tank's slots are shared by two chunks."""
    runs = {}
    for threads in (1, 3):
        sim = Simulator(build_scene(dam_break("run.tanks=2", "run.duration_s=0.1", f"run.cpu_threads={threads}")), "cpu")
        assert sim.ws.launcher.threads == threads
        sim.advance_to(0.01)
        runs[threads] = (sim.steps, sim.particles())
    assert runs[1][0] == runs[3][0] > 10
    for key in ("pos", "vel", "rho"):
        np.testing.assert_array_equal(runs[1][1][key], runs[3][1][key])


def test_cpu_threads_resolve_to_the_available_cores():
    from solver.core.kernels.common import REDUCE_SLOTS
    from solver.core.launch import available_cores, resolve_cpu_threads

    assert resolve_cpu_threads(0) == available_cores() >= 1
    assert resolve_cpu_threads(5) == 5
    assert resolve_cpu_threads(10_000) == REDUCE_SLOTS == 256  # every chunk keeps a time-step slot


_FORKED = {}


def _advance_in_child(t_end):
    sim = _FORKED["sim"]
    sim.advance_to(t_end)
    return sim.particles()["pos"]


def test_cpu_threads_work_in_a_forked_child():
    """A simulator whose thread pool started before a fork (multiprocessing's fork start method) keeps
    stepping in the child, which has none of the parent's worker threads, and gives the parent's numbers."""
    import multiprocessing as mp

    sim = Simulator(build_scene(dam_break("run.tanks=2", "run.duration_s=0.1", "run.cpu_threads=2")), "cpu")
    assert sim.ws.launcher.threads == 2
    sim.advance_to(0.004)  # the pool exists now
    _FORKED["sim"] = sim
    with mp.get_context("fork").Pool(1) as pool:
        child = pool.apply_async(_advance_in_child, (0.008,)).get(timeout=120)
    sim.advance_to(0.008)
    np.testing.assert_array_equal(child, sim.particles()["pos"])
