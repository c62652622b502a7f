"""One seeded episode of the vector env, saved for a bit-for-bit comparison with another process.

    python benchmarks/env_repeat.py OUT.npz [--config C] [--set K=V ...] [--num-envs 4] [--steps 20]
                                    [--device cuda] [--cache-dir DIR]
    python benchmarks/env_repeat.py --compare A.npz B.npz

The actions come from a seeded generator, so two runs of the same command on the same card must
save the same observations and rewards (with a fresh --cache-dir each, the warm-up is repeated too).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np


def episode(config, overrides, num_envs, steps, device, cache_dir, seed=0) -> dict[str, np.ndarray]:
    import owsc_env

    env = owsc_env.OWSCVectorEnv(config, num_envs=num_envs, overrides=overrides, control_interval_s=0.1,
                                 episode_s=0.1 * steps, warm_phases=4, cache_dir=cache_dir, device=device)
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = {"obs": [obs], "reward": [], "damping": []}
    for _ in range(steps):
        obs, reward, _, _, info = env.step(rng.uniform(-1, 1, env.action_space.shape).astype(np.float32))
        out["obs"].append(obs)
        out["reward"].append(reward)
        out["damping"].append(np.stack(info["damping"]))
    return {k: np.asarray(v) for k, v in out.items()}


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="env_repeat", description=__doc__.split("\n\n")[0])
    p.add_argument("out", nargs="?")
    p.add_argument("--compare", nargs=2, metavar=("A", "B"))
    p.add_argument("--config", default="configs/paper/wc4.yaml")
    p.add_argument("--set", action="append", default=None, dest="overrides", metavar="KEY=VALUE")
    p.add_argument("--num-envs", type=int, default=4)
    p.add_argument("--steps", type=int, default=20)
    p.add_argument("--device", default=None)
    p.add_argument("--cache-dir", default=None)
    args = p.parse_args(argv)
    if args.compare:
        a, b = (np.load(f) for f in args.compare)
        same = {k: bool(np.array_equal(a[k], b[k])) for k in a.files}
        print(f"{args.compare[0]} vs {args.compare[1]}: " + ", ".join(f"{k} {'identical' if v else 'DIFFER'}" for k, v in same.items()))
        return 0 if all(same.values()) else 1
    if not args.out:
        p.error("give OUT.npz, or --compare A B")
    from solver.running.warp_log import set_warp_log_level

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    overrides = args.overrides if args.overrides is not None else ["flaps.count=1", "waves.height_over_dp=4.9"]
    res = episode(args.config, overrides, args.num_envs, args.steps, args.device, args.cache_dir)
    np.savez(args.out, **res)
    print(f"wrote {args.out}: {args.steps} steps of {args.num_envs} tanks, mean reward {res['reward'].mean():.5f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
