"""``owsc train``: a stable-baselines3 PPO or SAC agent on OWSCVectorEnv (many tanks in one simulation).

    owsc train CONFIG --algo ppo|sac [--agent-config configs/agents/owsc.yaml] [--timesteps N] [--num-envs N]
               [--set K=V ...] [--device cpu|cuda] [--torch-device cpu|cuda] [--out DIR] [--seed S]
               [--cache-dir DIR] [--no-progress]
    owsc train --resume DIR [--timesteps N] [--device cpu|cuda] [--torch-device ...] [--no-progress]

The run folder (--out, new or empty; default runs/train/<config>/<timestamp>) gets ``config.yaml``
(the resolved scene, the env arguments, the algorithm, its hyperparameters, the seed and each command),
``model.zip``, ``checkpoints/`` (every ``checkpoint_steps`` tank-control steps: model, VecNormalize
statistics, SAC's replay buffer), ``vecnormalize.pkl`` (if the agent config normalises),
``replay_buffer.pkl`` (SAC), ``progress*.csv`` (SB3's training log), ``monitor_*.monitor.csv`` (one row
per episode: return = sum of the per-interval capture factors, length, wall time), ``summary.json``, and
with TensorBoard importable ``tb/``. ``--timesteps`` counts tank-control steps (SB3's timesteps: one
per tank per control interval). ``--resume`` continues from the newest of model.zip and the
checkpoints to ``--timesteps`` (default: the run's target), keeping the step count. SIGTERM or
Ctrl-C saves the model and exits 128 + the signal (143, 130). Exit 2: bad input, naming it.
"""

from __future__ import annotations

import argparse
import re
import signal
import sys
import time
import warnings
from pathlib import Path

import numpy as np
import yaml

from . import agent_config
from .device_arg import check_device
from .run_folder import CHECKPOINTS, CONFIG, MODEL, VECNORMALIZE

DEFAULT_AGENT_CONFIG = "configs/agents/owsc.yaml"
REPLAY_BUFFER = "replay_buffer.pkl"


def algo_class(name: str):
    from stable_baselines3 import PPO, SAC

    return {"ppo": PPO, "sac": SAC}[name]


TORCH_DEVICE_TYPES = ("cpu", "cuda", "mps")
SEED_MAX = 2**32 - 1  # numpy's seeds


def torch_device_problem(name: str) -> str | None:
    """What is wrong with ``--torch-device name`` (torch cannot parse it, it names no device SB3 trains on,
    or a CUDA index beyond the cards present), or None. "auto" is SB3's: CUDA when present."""
    if name == "auto":
        return None
    import torch

    try:
        dev = torch.device(name)
    except (RuntimeError, TypeError, ValueError):
        return f"{name!r} is not a torch device; use cpu, cuda, cuda:N, mps or auto"
    if dev.type not in TORCH_DEVICE_TYPES:
        return f"{name!r} is not a device to train on; use cpu, cuda, cuda:N, mps or auto"
    count = torch.cuda.device_count() if dev.type == "cuda" and torch.cuda.is_available() else 0
    if dev.type == "cuda" and dev.index is not None and count and dev.index >= count:
        return f"{name!r}: there are {count} CUDA devices (cuda:0 to cuda:{count - 1})"
    return None


def _parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="owsc train", description=__doc__.split("\n\n")[0])
    p.add_argument("config", nargs="?", help="a flap scene (case: waves, flaps.count >= 1)")
    p.add_argument("--algo", choices=("ppo", "sac"), help="SB3 algorithm")
    p.add_argument("--agent-config", default=None, help=f"hyperparameters (default {DEFAULT_AGENT_CONFIG})")
    p.add_argument("--timesteps", type=int, default=None, help="total tank-control steps (default: the agent config's)")
    p.add_argument("--num-envs", type=int, default=None, help="tanks in the simulation (default: the agent config's)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE", help="config override")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None, help="simulation device (default CUDA when present)")
    p.add_argument("--torch-device", default="cpu", help="torch device of the networks (default cpu: small MLPs)")
    p.add_argument("--out", default=None, help="new or empty run folder (default runs/train/<config>/<timestamp>)")
    p.add_argument("--resume", default=None, metavar="DIR", help="continue the run in DIR")
    p.add_argument("--seed", type=int, default=None, help="seed of the networks and the tanks' start phases (default 0)")
    p.add_argument("--cache-dir", default=None, help="warm-start cache (default $OWSC_CACHE or ~/.cache/owsc_env)")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    return p


def make_env(spec: dict, device: str | None, cache_dir):
    """OWSCVectorEnv of the run's env section as an SB3 VecEnv (no VecMonitor or VecNormalize yet)."""
    import owsc_env

    from .sb3_vec_env import OWSCSB3VecEnv

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        venv = owsc_env.OWSCVectorEnv(spec["config"], num_envs=spec["num_envs"], overrides=spec["overrides"],
                                      device=device, cache_dir=cache_dir, **spec["args"])
    for w in caught:
        print(f"warning: {w.message}", file=sys.stderr)
    return OWSCSB3VecEnv(venv), [str(w.message) for w in caught]


class ProgressBar:
    """A tqdm bar over the tank-control steps, with the latest mean episode capture factor."""

    def __init__(self, total: int, enabled: bool):
        from stable_baselines3.common.callbacks import BaseCallback
        from tqdm import tqdm

        class _Callback(BaseCallback):
            def _on_training_start(cb):
                cb.bar = tqdm(total=total, initial=cb.model.num_timesteps, unit="step", disable=not enabled,
                              dynamic_ncols=True)

            def _on_step(cb) -> bool:
                cb.bar.update(cb.model.num_timesteps - cb.bar.n)
                buf = cb.model.ep_info_buffer
                if buf:
                    cb.bar.set_postfix(CF=f"{np.mean([e['r'] / e['l'] for e in buf]):.3f}", refresh=False)
                return True

            def _on_training_end(cb):
                cb.bar.close()

        self.callback = _Callback()


def newest_model(run: Path):
    """(path of the newest saved model, its steps): model.zip or the checkpoint with the most steps."""
    from stable_baselines3.common.save_util import load_from_zip_file

    found = []
    for f in (run / CHECKPOINTS).glob("model_*_steps.zip"):
        m = re.fullmatch(r"model_(\d+)_steps\.zip", f.name)
        if m:
            found.append((int(m.group(1)), f))
    if (run / MODEL).is_file():
        data, _, _ = load_from_zip_file(run / MODEL, load_data=True)
        found.append((int(data["num_timesteps"]), run / MODEL))
    if not found:
        raise FileNotFoundError(f"--resume {run}: no model.zip and no checkpoint to resume from")
    steps, path = max(found, key=lambda s: (s[0], s[1].name == MODEL))
    return path, steps


def _companion(model_path: Path, what: str, root_name: str) -> Path:
    """The VecNormalize or replay-buffer file saved with a model: checkpoints/model_<what>_N_steps.pkl or root_name."""
    if model_path.parent.name == CHECKPOINTS:
        steps = re.fullmatch(r"model_(\d+)_steps\.zip", model_path.name).group(1)
        return model_path.parent / f"model_{what}_{steps}_steps.pkl"
    return model_path.parent / root_name


def _resolve_new(args, parser) -> dict:
    if args.config is None or args.algo is None:
        parser.error("a CONFIG and --algo are needed (or --resume DIR)")
    try:  # the hyperparameters too, against SB3's signatures: before the env is built
        agent = agent_config.load(args.agent_config or DEFAULT_AGENT_CONFIG, args.algo)
    except (OSError, ValueError) as e:
        parser.error(f"argument --agent-config: {e}")
    num_envs = args.num_envs if args.num_envs is not None else agent["n_envs"]
    timesteps = args.timesteps if args.timesteps is not None else agent["n_timesteps"]
    for name, v in (("--num-envs", num_envs), ("--timesteps", timesteps)):
        if v < 1:
            parser.error(f"argument {name}: must be >= 1, got {v}")
    return {"env_id": agent_config.ENV_ID,
            "env": {"config": args.config, "overrides": list(args.overrides), "num_envs": num_envs, "args": agent["env"]},
            "agent": {"algo": args.algo, "agent_config": agent["source"], "hyperparams": agent["hyperparams"],
                      "normalize": agent["hyperparams"].get("normalize", False), "seed": args.seed or 0,
                      "timesteps": timesteps, "checkpoint_steps": agent["checkpoint_steps"]},
            "commands": []}


def _learn(model, run: Path, total: int, checkpoint_steps: int, num_envs: int, progress: bool) -> int | None:
    """model.learn up to ``total`` steps with checkpoints and the progress bar; the signal that stopped it
    (SIGTERM, SIGINT) or None."""
    from stable_baselines3.common.callbacks import CallbackList, CheckpointCallback

    ckpt = CheckpointCallback(max(1, checkpoint_steps // num_envs), str(run / CHECKPOINTS), name_prefix="model",
                              save_replay_buffer=True, save_vecnormalize=True)
    bar = ProgressBar(total, progress)

    def stop(signum, frame):
        raise KeyboardInterrupt(signum)

    previous = signal.signal(signal.SIGTERM, stop)
    try:
        model.learn(max(0, total - model.num_timesteps), callback=CallbackList([ckpt, bar.callback]),
                    reset_num_timesteps=False)
        return None
    except KeyboardInterrupt as e:
        return e.args[0] if e.args and isinstance(e.args[0], int) else signal.SIGINT
    finally:
        signal.signal(signal.SIGTERM, previous)


def _logger(run: Path, start_steps: int):
    from stable_baselines3.common.logger import CSVOutputFormat, Logger, TensorBoardOutputFormat

    name = "progress.csv" if start_steps == 0 else f"progress_from_{start_steps}.csv"
    formats = [CSVOutputFormat(str(run / name))]
    try:
        import tensorboard  # noqa: F401  (optional)
    except ImportError:
        pass
    else:
        formats.append(TensorBoardOutputFormat(str(run / "tb")))
    return Logger(str(run), formats)


def save_run(model, run: Path) -> None:
    """model.zip, the VecNormalize statistics and SAC's replay buffer at the run folder's root."""
    model.save(run / MODEL)
    if model.get_vec_normalize_env() is not None:
        model.get_vec_normalize_env().save(str(run / VECNORMALIZE))
    if hasattr(model, "replay_buffer") and model.replay_buffer is not None:
        model.save_replay_buffer(run / REPLAY_BUFFER)


def _build_model(args, agent: dict, vec, monitor: Path, model_path: Path | None):
    """The SB3 model on ``vec`` (through VecMonitor to ``monitor``, and VecNormalize): loaded from
    ``model_path`` (a resume) or new from the agent's hyperparameters."""
    from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

    policy, kwargs, norm = agent_config.sb3_kwargs(agent["hyperparams"])
    env = VecMonitor(vec, filename=str(monitor))
    cls = algo_class(agent["algo"])
    if model_path is not None:
        if norm is not None:
            env = VecNormalize.load(str(_companion(model_path, "vecnormalize", VECNORMALIZE)), env)
        model = cls.load(model_path, env=env, device=args.torch_device)
        replay = _companion(model_path, "replay_buffer", REPLAY_BUFFER)
        if hasattr(model, "replay_buffer") and replay.is_file():
            model.load_replay_buffer(replay)
        vec.seed(agent["seed"] + model.num_timesteps)  # a fresh stream of start phases
        return model
    if norm is not None:
        env = VecNormalize(env, **norm)
    return cls(policy, env, seed=agent["seed"], device=args.torch_device, verbose=0, **kwargs)


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else list(argv)
    parser = _parser()
    args = parser.parse_args(argv)
    from solver.running import output
    from solver.errors import ConfigError

    from solver.running.warp_log import set_warp_log_level

    set_warp_log_level()  # no module-load chatter unless $OWSC_WARP_LOG=info
    check_device(args, parser)
    problem = torch_device_problem(args.torch_device)
    if problem:
        parser.error(f"argument --torch-device: {problem}")
    if args.seed is not None and not 0 <= args.seed <= SEED_MAX:
        parser.error(f"argument --seed: must be in [0, {SEED_MAX}], got {args.seed}")
    if args.timesteps is not None and args.timesteps < 1:
        parser.error(f"argument --timesteps: must be >= 1, got {args.timesteps}")
    if args.resume:
        # The run folder fixes what these choose; silently ignoring them would train something else than asked.
        fixed = {"CONFIG": args.config, "--algo": args.algo, "--agent-config": args.agent_config,
                 "--num-envs": args.num_envs, "--set": args.overrides or None, "--out": args.out, "--seed": args.seed}
        given = [name for name, v in fixed.items() if v is not None]
        if given:
            parser.error(f"argument --resume: {', '.join(given)} cannot change a run being resumed (its folder's "
                         f"{CONFIG} fixes them); only --timesteps, --device, --torch-device, --cache-dir and --no-progress apply")
        run = Path(args.resume)
        try:
            with open(run / CONFIG) as f:
                spec = yaml.safe_load(f)
            model_path, start = newest_model(run)
        except OSError as e:
            parser.error(f"argument --resume: {e}")
        if args.timesteps is not None:
            spec["agent"]["timesteps"] = args.timesteps
    else:
        spec = _resolve_new(args, parser)
        from .env_args import check_new_out

        check_new_out(parser, args.out)  # before the env is built
        start = 0
    cache_dir = args.cache_dir if args.cache_dir is not None else spec["env"].get("cache_dir")
    try:
        vec, notes = make_env(spec["env"], args.device, cache_dir)
    except ConfigError as e:
        parser.error(str(e))
    except ValueError as e:
        parser.error(f"argument config: {e}" if "config" in str(e) else str(e))
    top = None
    if not args.resume:
        try:
            run, top = output.prepare_run_dir(args.out, Path(args.config).stem, root="runs/train")
        except FileExistsError as e:
            parser.error(f"argument --out: {e}")
        spec["env"]["cache_dir"] = None if cache_dir is None else str(cache_dir)
        spec["scene"] = vec.venv.sim.config.to_dict()
    spec["commands"].append({"argv": ["owsc", "train", *argv], "start_steps": start, "device": vec.venv.sim.device_name,
                             "torch_device": args.torch_device, "warnings": notes})
    output.write_text(run / CONFIG, yaml.safe_dump(spec, sort_keys=False))

    agent = spec["agent"]
    monitor = run / f"monitor_{start}"
    try:
        model = _build_model(args, agent, vec, monitor, model_path if args.resume else None)
    except BaseException:
        if not args.resume:  # a new run that could not start: take its folder back, so --out stays usable
            Path(f"{monitor}.monitor.csv").unlink(missing_ok=True)
            output.discard_run_dir(run, top)
        raise
    model.set_logger(_logger(run, start))
    wall0 = time.perf_counter()
    stopped = _learn(model, run, agent["timesteps"], agent["checkpoint_steps"], vec.num_envs, not args.no_progress)
    wall = time.perf_counter() - wall0
    finished = stopped is None
    save_run(model, run)
    episodes = list(model.ep_info_buffer)
    cf = float(np.mean([e["r"] / e["l"] for e in episodes])) if episodes else None
    steps = model.num_timesteps - start
    summary = {"algo": agent["algo"], "num_timesteps": model.num_timesteps, "target_timesteps": agent["timesteps"],
               "finished": finished, "steps_this_command": steps, "wall_time_s": wall,
               "tank_steps_per_s": steps / wall if wall > 0 else None, "num_envs": vec.num_envs,
               "recent_episodes": len(episodes), "recent_mean_capture_factor": cf}
    output.write_json(run / "summary.json", summary)
    print(f"{agent['algo']}: {model.num_timesteps} of {agent['timesteps']} steps ({steps} now, {wall:.1f} s, "
          f"{summary['tank_steps_per_s'] or 0:.1f} tank-steps/s), recent mean episode CF "
          f"{'-' if cf is None else f'{cf:.4f}'}" + ("" if finished else "  INTERRUPTED: owsc train --resume " + str(run)))
    print(f"wrote {run}")
    return 0 if finished else 128 + int(stopped)


if __name__ == "__main__":
    sys.exit(main())
