"""An episode of OWSCEnv drawn frame by frame (render_mode="rgb_array") into an animated GIF.

    python benchmarks/episode_gif.py OUT.gif [--config configs/tiny/single_flap.yaml] [--set K=V ...]
                                     [--damping NU] [--steps 40] [--control-interval-s 0.05] [--device cpu]

Needs Pillow (it comes with the [plots] extra's matplotlib). The README's episode is
`python benchmarks/episode_gif.py docs/figures/episode_tiny.gif --device cpu`.
"""

from __future__ import annotations

import argparse
import sys


def main(argv=None) -> int:
    p = argparse.ArgumentParser(prog="episode_gif", description=__doc__.split("\n\n")[0])
    p.add_argument("out")
    p.add_argument("--config", default="configs/tiny/single_flap.yaml")
    p.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE")
    p.add_argument("--damping", type=float, default=0.5, help="constant PTO damping (N m s/rad per m)")
    p.add_argument("--steps", type=int, default=40)
    p.add_argument("--control-interval-s", type=float, default=0.05)
    p.add_argument("--device", default=None)
    args = p.parse_args(argv)
    import numpy as np
    from solver.running.warp_log import set_warp_log_level
    from PIL import Image

    import owsc_env
    from agents.policies import ConstantDamping

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    env = owsc_env.OWSCEnv(args.config, overrides=args.overrides, control_interval_s=args.control_interval_s,
                           episode_s=args.steps * args.control_interval_s, nu_min=0.01, nu_max=max(100.0, args.damping),
                           warm_phases=1, device=args.device, render_mode="rgb_array")
    policy = ConstantDamping(args.damping, env)
    obs, _ = env.reset(seed=0)
    frames = [env.render()]
    for _ in range(args.steps):
        obs, *_ = env.step(policy(obs))
        frames.append(env.render())
    images = [Image.fromarray(np.asarray(f, np.uint8)) for f in frames]
    images[0].save(args.out, save_all=True, append_images=images[1:], duration=int(1000 * args.control_interval_s),
                   loop=0)
    print(f"wrote {args.out}: {len(images)} frames of {images[0].size[0]} x {images[0].size[1]} px")
    return 0


if __name__ == "__main__":
    sys.exit(main())
