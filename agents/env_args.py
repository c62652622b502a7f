"""The env arguments of owsc search and owsc compare: a trained model's, else an agent config's env
section, with command-line flags on top; and the OWSCVectorEnv they make."""

from __future__ import annotations

import sys
import warnings

from . import agent_config

FLAGS = {"control_interval_s": float, "episode_s": float, "nu_min": float, "nu_max": float, "warm_phases": int,
         "warmup_s": float}


def add_arguments(p) -> None:
    p.add_argument("config", help="a flap scene (case: waves, flaps.count >= 1)")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="config override (after a model's own)")
    p.add_argument("--agent-config", default="configs/agents/owsc.yaml",
                   help="env arguments from its env section where no model gives them (default configs/agents/owsc.yaml)")
    for name, kind in FLAGS.items():
        p.add_argument(f"--{name.replace('_', '-')}", type=kind, default=None, help=f"env argument {name} (overrides)")
    p.add_argument("--cache-dir", default=None, help="warm-start cache (default $OWSC_CACHE or ~/.cache/owsc_env)")
    p.add_argument("--device", choices=("cpu", "cuda"), default=None, help="default: CUDA when present")
    p.add_argument("--out", default=None, help="new or empty folder")


def resolve(args, model_env: dict | None) -> dict:
    """{"config", "overrides", "args"}: the model's env (its scene file and overrides, then ``--set``) or the
    agent config's env section with args.config, each with the flags given on top."""
    if model_env is not None:
        env_args = dict(model_env["args"])
        overrides = list(model_env["overrides"]) + list(args.overrides)
    else:
        env_args = dict(agent_config.load(args.agent_config, "ppo")["env"])
        overrides = list(args.overrides)
    env_args.update({k: getattr(args, k) for k in FLAGS if getattr(args, k) is not None})
    return {"config": args.config, "overrides": overrides, "args": env_args}


def make_vector_env(spec: dict, num_envs: int, device, cache_dir):
    """OWSCVectorEnv of ``spec`` with ``num_envs`` tanks; its warnings printed once and returned."""
    import owsc_env

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        venv = owsc_env.OWSCVectorEnv(spec["config"], num_envs=num_envs, overrides=spec["overrides"], device=device,
                                      cache_dir=cache_dir, **spec["args"])
    notes = [str(w.message) for w in caught]
    for note in notes:
        print(f"warning: {note}", file=sys.stderr)
    return venv, notes


def make_vector_env_or_exit(parser, spec: dict, num_envs: int, device, cache_dir):
    """make_vector_env for a command: a config problem ends as ``parser.error`` naming its field."""
    from solver.errors import ConfigError

    try:
        return make_vector_env(spec, num_envs, device, cache_dir)
    except ConfigError as e:
        parser.error(str(e))
    except ValueError as e:
        parser.error(f"argument config: {e}" if "config" in str(e) else str(e))
