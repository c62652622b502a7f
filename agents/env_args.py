"""The env arguments of owsc search and owsc compare: a trained model's, else an agent config's env
section, with command-line flags on top; and the OWSCVectorEnv they make.

The checks here (``check_flags``, ``check_phases``) run before the env is built or
any output folder is made, and end as ``parser.error`` naming the option."""

from __future__ import annotations

import math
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
        env_args = dict(agent_config.load(args.agent_config, "ppo", check_algo=False)["env"])
        overrides = list(args.overrides)
    env_args.update({k: getattr(args, k) for k in FLAGS if getattr(args, k) is not None})
    return {"config": args.config, "overrides": overrides, "args": env_args}


def flag(name: str) -> str:
    """The command-line option of env argument ``name`` (``warm_phases`` -> ``--warm-phases``)."""
    return f"--{name.replace('_', '-')}"


def check_flags(args, parser) -> None:
    """``parser.error`` naming the first env flag given with a value the env would refuse: a count of
    warm phases below 1, a time or damping that is not finite or not > 0 (``--nu-min``: >= 0), or
    ``--nu-max`` not above ``--nu-min``."""
    for name in FLAGS:
        v = getattr(args, name, None)
        if v is None:
            continue
        if name == "warm_phases":
            if v < 1:
                parser.error(f"argument {flag(name)}: must be an integer >= 1, got {v}")
        elif name == "nu_min":
            if not (math.isfinite(v) and v >= 0):
                parser.error(f"argument {flag(name)}: must be finite and >= 0, got {v}")
        elif not (math.isfinite(v) and v > 0):
            parser.error(f"argument {flag(name)}: must be finite and > 0, got {v}")
    lo, hi = getattr(args, "nu_min", None), getattr(args, "nu_max", None)
    if lo is not None and hi is not None and not hi > lo:
        parser.error(f"argument --nu-max: must be > --nu-min ({lo}), got {hi}")


def env_value(spec: dict, name: str):
    """The value of env argument ``name`` that ``spec`` gives the env: its own, else OWSCVectorEnv's default."""
    if spec["args"].get(name) is not None:
        return spec["args"][name]
    import inspect

    import owsc_env

    return inspect.signature(owsc_env.OWSCVectorEnv.__init__).parameters[name].default


def check_phases(parser, phases, spec: dict) -> list[int]:
    """The warm phases to start from: ``phases`` (``--phases``; default all ``warm_phases`` of the env),
    each an index in [0, warm_phases); else ``parser.error`` naming ``--phases`` (or ``--warm-phases``)."""
    n = env_value(spec, "warm_phases")
    if not (isinstance(n, int) and n >= 1):
        parser.error(f"argument --warm-phases: must be an integer >= 1, got {n!r}")
    if phases is None:
        return list(range(n))
    bad = [k for k in phases if not 0 <= k < n]
    if bad:
        parser.error(f"argument --phases: {' '.join(map(str, bad))} out of range: the env has warm_phases = {n}, "
                     f"phases 0 to {n - 1}")
    return list(phases)


def damping_range(spec: dict) -> tuple[float, float]:
    """(nu_min, nu_max) of the env that ``spec`` makes (N m s/rad per m)."""
    return float(env_value(spec, "nu_min")), float(env_value(spec, "nu_max"))


def check_new_out(parser, out) -> None:
    """``parser.error`` naming ``--out`` where prepare_run_dir would refuse it later, after the env is built:
    a file, or a folder that is not empty."""
    if out is None:
        return
    from solver.running.output import check_new_out as new_out

    try:
        new_out(out)
    except FileExistsError as e:
        parser.error(f"argument --out: {e}")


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
