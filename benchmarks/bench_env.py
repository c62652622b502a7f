"""Env timings: warm-up (cache miss), make (cache hit), reset and control step of OWSCEnv and of
OWSCVectorEnv at several batch sizes, and the cost of a batch's checkpoint (agents.rollout_checkpoint:
TankBatch.state_dict written as a compressed .npz, then read and loaded back).

    python benchmarks/bench_env.py [--config configs/tiny/single_flap.yaml] [--set KEY=VALUE ...] [--device cpu|cuda]
                                   [--num-envs 1,4] [--control-interval-s 0.05] [--steps 5]
                                   [--warmup-s S] [--warm-phases K] [--out FILE.json]

The warm-up is timed in a fresh cache folder, so it is the one-off cost of a new scene. With --profile (CUDA)
each batch size also gets the GPU time per solver step of each kernel over 8 eagerly launched steps
(solver.running.bench.profile_kernels), beside the graphed wall time per solver step of the timed control
steps: a kernel sum well below that wall time is time the GPU waits on launches or the host.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
import tempfile
import time
import warnings


def _timed(fn):
    t0 = time.perf_counter()
    out = fn()
    return out, time.perf_counter() - t0


def checkpoint_cost(venv, path: Path) -> dict:
    """Wall time of writing and of loading back the batch's state (what a sweep's checkpoint holds
    besides its small records), and the file's size."""
    import numpy as np

    from solver.running import output

    tanks = venv.unwrapped.tanks
    _, t_save = _timed(lambda: output.write_npz(path, **tanks.state_dict()))

    def load():
        with np.load(path) as f:
            tanks.load_state_dict({k: f[k] for k in f.files})

    _, t_load = _timed(load)
    return {"checkpoint_save_wall_s": t_save, "checkpoint_load_wall_s": t_load, "checkpoint_bytes": path.stat().st_size}


def bench(config: str, device: str | None, num_envs: list[int], control_interval_s: float, steps: int,
          warmup_s: float | None, warm_phases: int, overrides: list[str] = (), profile: bool = False) -> dict:
    import numpy as np

    import owsc_env
    from owsc_env import warm_start

    with tempfile.TemporaryDirectory() as cache:
        kw = dict(overrides=list(overrides), control_interval_s=control_interval_s, episode_s=control_interval_s * (steps + 1),
                  warm_phases=warm_phases, warmup_s=warmup_s, cache_dir=cache, device=device)
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")  # the clean-window warning says nothing about speed
            env, t_warm = _timed(lambda: owsc_env.OWSCEnv(config, **kw))
            warm_start._MEMORY.clear()
            env, t_make = _timed(lambda: owsc_env.OWSCEnv(config, **kw))  # from the npz on disk
            out = {"config": config, "device": env.sim.device_name, "particles_per_tank": env.sim.model.n_per_tank,
                   "control_interval_s": control_interval_s, "warmup_s": env.tanks.warmup_s, "warm_phases": warm_phases,
                   "warm_up_wall_s": t_warm, "make_from_disk_cache_wall_s": t_make}
            resets = [_timed(lambda s=s: env.reset(seed=s))[1] for s in range(5)]
            env.reset(seed=0)
            step_times = [_timed(lambda: env.step(np.zeros(env.action_space.shape, np.float32)))[1] for _ in range(steps)]
            out["single"] = {"reset_wall_s": float(np.median(resets)), "step_wall_s": float(np.median(step_times))}
            out["vector"] = []
            for n in num_envs:
                venv = owsc_env.OWSCVectorEnv(config, num_envs=n, **kw)
                _, t_reset = _timed(lambda: venv.reset(seed=0))
                a = np.zeros(venv.action_space.shape, np.float32)
                venv.step(a)  # the first step captures the CUDA graph: not timed
                sim_wall0, batch0 = venv.sim.wall_time_s, venv.sim.batch_steps
                times = [_timed(lambda: venv.step(a))[1] for _ in range(steps)]
                step = float(np.median(times))
                # Env overhead: the part of the step wall time spent outside Simulator.advance_to.
                sim_share = (venv.sim.wall_time_s - sim_wall0) / sum(times)
                out["vector"].append({"num_envs": n, "reset_wall_s": t_reset, "step_wall_s": step,
                                      "env_steps_per_s": n / step, "env_overhead": 1.0 - sim_share,
                                      "solver_steps_per_control_step": (venv.sim.batch_steps - batch0) / steps,
                                      "particle_steps_per_s": venv.sim.model.n * (venv.sim.batch_steps - batch0) / sum(times),
                                      "wall_ms_per_solver_step": 1e3 * sum(times) / (venv.sim.batch_steps - batch0)})
                if profile:
                    from solver.running.bench import profile_kernels

                    kernels = profile_kernels(venv.sim, 8)
                    out["vector"][-1].update(kernel_ms_per_step=kernels, kernel_sum_ms_per_step=sum(kernels.values()))
                out["vector"][-1].update(checkpoint_cost(venv, Path(cache) / f"checkpoint_{n}.npz"))
                venv.close()
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="bench_env", description=__doc__.split("\n\n")[0])
    p.add_argument("--config", default="configs/tiny/single_flap.yaml")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None)
    p.add_argument("--num-envs", default="1,4", help="comma-separated batch sizes of the vector env")
    p.add_argument("--control-interval-s", type=float, default=0.05)
    p.add_argument("--steps", type=int, default=5, help="control steps timed per env (median reported)")
    p.add_argument("--warmup-s", type=float, default=None, help="default: the env's rule")
    p.add_argument("--warm-phases", type=int, default=2)
    p.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE",
                   help="config override, as for owsc run")
    p.add_argument("--profile", action="store_true", help="also time each kernel per solver step (CUDA)")
    p.add_argument("--out", default=None, help="also write the results here (JSON)")
    args = p.parse_args(argv)
    try:
        num_envs = [int(n) for n in args.num_envs.split(",")]
    except ValueError:
        p.error(f"argument --num-envs: comma-separated integers, got {args.num_envs!r}")
    if args.steps < 1:
        p.error(f"argument --steps: must be >= 1, got {args.steps}")
    from solver.running.warp_log import set_warp_log_level

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    res = bench(args.config, args.device, num_envs, args.control_interval_s, args.steps, args.warmup_s, args.warm_phases,
                args.overrides, args.profile)
    print(f"{res['device']}, {res['particles_per_tank']} particles per tank, control interval {args.control_interval_s} s")
    print(f"warm-up {res['warm_up_wall_s']:.2f} s (once per scene), make from the disk cache {res['make_from_disk_cache_wall_s']:.2f} s")
    print(f"OWSCEnv: reset {res['single']['reset_wall_s'] * 1e3:.2f} ms, step {res['single']['step_wall_s']:.3f} s")
    for v in res["vector"]:
        print(f"OWSCVectorEnv({v['num_envs']}): reset {v['reset_wall_s'] * 1e3:.1f} ms, step {v['step_wall_s']:.3f} s, "
              f"{v['env_steps_per_s']:.2f} env steps/s, env overhead {100 * v['env_overhead']:.1f} %, "
              f"{v['solver_steps_per_control_step']:.0f} solver steps, {v['particle_steps_per_s']:.3g} particle-steps/s; "
              f"checkpoint {v['checkpoint_bytes'] / 1e6:.2f} MB, save {v['checkpoint_save_wall_s']:.2f} s, "
              f"load {v['checkpoint_load_wall_s']:.2f} s")
        if v.get("kernel_ms_per_step"):
            top = ", ".join(f"{k} {ms:.3f}" for k, ms in list(v["kernel_ms_per_step"].items())[:8])
            print(f"  per solver step: wall {v['wall_ms_per_solver_step']:.3f} ms (graphed), kernels {v['kernel_sum_ms_per_step']:.3f} ms "
                  f"(eager); the most (ms): {top}")
    if args.out:
        from solver.running import output
        output.write_json(args.out, res)
    return 0


if __name__ == "__main__":
    sys.exit(main())
