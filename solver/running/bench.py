"""Throughput benchmark: particle-steps per second of the full scheme on a fixed dam-break scene.

The scene is a 2:1 water column (width a = 1 m) in a 4 m tank, with dp chosen for each target
particle count; it runs the configured scheme (default: symplectic, renormalised delta-SPH,
shifting) for a warm-up and then a timed number of steps while the flow is developing.
"""

from __future__ import annotations

import math
import numbers
import time
from collections import defaultdict

import warp as wp

from ..config import load_config

MAX_PARTICLES = 400_000_000  # the tank's lattice (about 4.8 sites a particle) within 32-bit particle ids


def bench_config(target_particles: int, overrides: list[str] | None = None):
    a = 1.0
    dp = math.sqrt(2 * a * a / target_particles)
    base = ["case=dam_break", "tank.length_m=4.0", "tank.height_m=2.4", f"tank.water_depth_m={2 * a}",
            f"tank.water_length_m={a}", f"sph.dp={dp}", "run.duration_s=100", "run.output_interval_s=100",
            "run.progress=false"]
    return load_config(None, base + list(overrides or []))


def _is_int(v) -> bool:
    return isinstance(v, numbers.Integral) and not isinstance(v, bool)


def check_bench_arguments(sizes, steps, warmup_steps) -> list[int]:
    """run_bench's arguments: a ValueError naming the one that is not a whole number in range; the sizes as a list."""
    if isinstance(sizes, (str, bytes)) or not hasattr(sizes, "__iter__"):
        raise ValueError(f"run_bench: sizes must be a list of particle counts, got {sizes!r}")
    sizes = list(sizes)
    if not sizes:
        raise ValueError("run_bench: sizes is empty; give at least one particle count")
    for target in sizes:
        if not _is_int(target) or not 1000 <= target <= MAX_PARTICLES:
            raise ValueError(f"run_bench: sizes must be whole particle counts from 1000 to {MAX_PARTICLES:,}, "
                             f"got {target!r}")
    if not _is_int(steps) or steps < 1:
        raise ValueError(f"run_bench: steps must be a whole number of at least 1, got {steps!r}")
    if not _is_int(warmup_steps) or warmup_steps < 0:
        raise ValueError(f"run_bench: warmup_steps must be a whole number of at least 0, got {warmup_steps!r}")
    return sizes


def run_bench(sizes: list[int], device: str | None, steps: int = 200, warmup_steps: int = 64,
              overrides: list[str] | None = None, profile: bool = False, log=print) -> list[dict]:
    from ..core.simulator import Simulator
    from ..scene.build import build_scene

    sizes = check_bench_arguments(sizes, steps, warmup_steps)
    configs = [bench_config(target, overrides) for target in sizes]  # a bad override stops before any size runs
    results = []
    for target, cfg in zip(sizes, configs):
        sim = Simulator(build_scene(cfg), device)
        sim.advance_steps(warmup_steps)  # compiles, captures the graph, leaves the t = 0 transient
        s0, t0 = sim.steps, time.perf_counter()
        sim.advance_steps(steps)
        wall = time.perf_counter() - t0
        n_steps = sim.steps - s0
        rate = sim.model.n * n_steps / wall
        row = {"target_particles": target, "particles": sim.model.n, "fluid_particles": sim.model.n_fluid,
               "dp_m": cfg.sph.dp, "steps": n_steps, "wall_time_s": wall, "sim_time_s": sim.time_s,
               "particle_steps_per_s": rate, "ms_per_step": 1e3 * wall / n_steps, "device": sim.device_name,
               "cuda_graph": sim.use_graphs, "integrator": cfg.sph.integrator,
               "density_diffusion": cfg.sph.density_diffusion, "shifting": cfg.sph.shifting.enabled,
               "block_steps": cfg.run.block_steps}
        if profile:
            row["kernel_ms_per_step"] = profile_kernels(sim, 8)
        log(f"{sim.model.n:>10d} particles  {n_steps:>5d} steps  {wall:8.3f} s  {rate:10.3e} particle-steps/s"
            f"  {row['ms_per_step']:.3f} ms/step  [{sim.device_name}]")
        results.append(row)
        del sim
    return results


def profile_kernels(sim, n_steps: int) -> dict[str, float]:
    """Mean GPU time per step of each kernel (eager launches, CUDA only)."""
    if not sim.model.device.is_cuda:
        return {}
    graphs = sim.use_graphs
    sim.use_graphs = False
    block = sim.block_steps
    sim.block_steps = n_steps
    wp.timing_begin(cuda_filter=wp.TIMING_ALL)
    sim.advance_steps(n_steps)
    results = wp.timing_end()
    sim.use_graphs, sim.block_steps = graphs, block
    acc = defaultdict(float)
    for r in results:
        acc[r.name] += r.elapsed
    return {k: v / n_steps for k, v in sorted(acc.items(), key=lambda kv: -kv[1])}
