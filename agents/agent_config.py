"""Agent configs (``configs/agents/*.yaml``), rl-baselines3-zoo style: plain YAML mappings keyed by env id.

    owsc_env/OWSC-v0:
      env: {control_interval_s: 0.15, episode_s: 3.6, nu_min: 2.0, nu_max: 200.0, ...}   # OWSCVectorEnv arguments
      n_envs: 64              # tanks in the one simulation (owsc train --num-envs overrides)
      n_timesteps: 80000      # tank-control steps (owsc train --timesteps overrides)
      checkpoint_steps: 10000 # a checkpoint every this many tank-control steps
      ppo: {policy: MlpPolicy, normalize: false, policy_kwargs: {net_arch: [64, 64], activation_fn: tanh}, ...}
      sac: {policy: MlpPolicy, train_freq: 1, gradient_steps: 16, ...}

An algorithm's section holds the keyword arguments of its SB3 class, plus ``policy`` and ``normalize``
(false, true, or VecNormalize's keyword arguments). Strings are never evaluated: ``activation_fn`` is a
name from ACTIVATIONS, ``train_freq`` an integer or a [number, "step"|"episode"] pair.

:func:`load` checks the file before anything is built (``check_hyperparams``): every key of the
algorithm's section against the SB3 class's constructor (and ``policy_kwargs`` against its policy's),
the type and range of each value, the activation and policy names; a problem is a ValueError naming
the file and the key (``agent config FILE: owsc_env/OWSC-v0.ppo.learning_rate: ...``).
"""

from __future__ import annotations

import difflib
import inspect
import math
from pathlib import Path

import yaml

ENV_ID = "owsc_env/OWSC-v0"
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
POLICIES = ("MlpPolicy",)  # the observation is a flat vector (SB3's CnnPolicy / MultiInputPolicy take images / dicts)
ENV_KEYS = ("control_interval_s", "episode_s", "nu_min", "nu_max", "damping_map", "warm_phases", "warmup_s",
            "wave_phase_obs", "angle_scale_rad")
TOP_KEYS = ("env", "n_envs", "n_timesteps", "checkpoint_steps")
ALGOS = ("ppo", "sac")
# Keyword arguments of the SB3 classes that owsc train sets itself, or that take Python objects (never read from YAML).
SET_BY_TRAIN = {"env": "the OWSC env", "seed": "owsc train --seed", "device": "owsc train --torch-device",
                "verbose": "owsc train"}
NOT_FROM_YAML = ("rollout_buffer_class", "replay_buffer_class", "action_noise", "features_extractor_class",
                 "optimizer_class", "observation_space", "action_space", "lr_schedule")


class _Problem(Exception):
    """A value's problem (the text after the key's name); ``sub``: the key inside a mapping it concerns."""

    def __init__(self, message: str, sub: str | None = None):
        super().__init__(message)
        self.sub = sub


def _yaml_number_hint(v) -> str:
    if isinstance(v, str):
        try:
            if not math.isfinite(float(v)):
                return ""
        except ValueError:
            return ""
        return f" (YAML reads {v} as text: write it with a dot and a signed exponent, e.g. 3.0e-4)"
    return ""


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _number(v, lo=None, hi=None, lo_open=False, none=False) -> None:
    if v is None and none:
        return
    rng = []
    if lo is not None:
        rng.append(f"{'>' if lo_open else '>='} {lo:g}")
    if hi is not None:
        rng.append(f"<= {hi:g}")
    want = "a finite number" + (" " + " and ".join(rng) if rng else "") + (" (or null)" if none else "")
    if not _is_number(v) or not math.isfinite(v) or (lo is not None and (v <= lo if lo_open else v < lo)) or (
            hi is not None and v > hi):
        raise _Problem(f"must be {want}, got {v!r}{_yaml_number_hint(v)}")


def _integer(v, lo=None, extra=()) -> None:
    if isinstance(v, int) and not isinstance(v, bool) and (v in extra or lo is None or v >= lo):
        return
    want = "an integer" + (f" >= {lo}" if lo is not None else "") + "".join(f" or {e}" for e in extra)
    raise _Problem(f"must be {want}, got {v!r}{_yaml_number_hint(v)}")


def _boolean(v) -> None:
    if not isinstance(v, bool):
        raise _Problem(f"must be true or false, got {v!r}")


def _mapping(v, none=True) -> None:
    if not (isinstance(v, dict) or (none and v is None)):
        raise _Problem(f"must be a mapping of keyword arguments, got {v!r}")


def _train_freq(v) -> None:
    if isinstance(v, int) and not isinstance(v, bool) and v >= 1:
        return
    if isinstance(v, (list, tuple)) and len(v) == 2 and isinstance(v[0], int) and not isinstance(v[0], bool) \
            and v[0] >= 1 and v[1] in ("step", "episode"):
        return
    raise _Problem(f"must be an integer >= 1 or a [N, \"step\"|\"episode\"] pair, got {v!r}")


def _auto_or_number(lo=None):
    def check(v):
        if isinstance(v, str) and v.startswith("auto"):
            rest = v[len("auto"):]
            if not rest:
                return
            try:
                x = float(rest[1:]) if rest.startswith("_") else math.nan
            except ValueError:
                x = math.nan
            if math.isfinite(x) and x > 0:
                return
            raise _Problem(f"must be 'auto', 'auto_X' (X > 0, the initial value) or a number, got {v!r}")
        try:
            _number(v, lo)
        except _Problem:
            raise _Problem(f"must be 'auto' or a finite number{'' if lo is None else f' >= {lo:g}'}, got {v!r}"
                           f"{_yaml_number_hint(v)}") from None
    return check


# Value rules by key (SB3 2.x names); a key without a rule is checked against the type of its default.
_RULES = {
    "learning_rate": lambda v: _number(v, 0, lo_open=True),
    "n_steps": lambda v: _integer(v, 1), "batch_size": lambda v: _integer(v, 1), "n_epochs": lambda v: _integer(v, 1),
    "gamma": lambda v: _number(v, 0, 1), "gae_lambda": lambda v: _number(v, 0, 1), "tau": lambda v: _number(v, 0, 1),
    "clip_range": lambda v: _number(v, 0, lo_open=True), "clip_range_vf": lambda v: _number(v, 0, lo_open=True, none=True),
    "vf_coef": lambda v: _number(v, 0), "max_grad_norm": lambda v: _number(v, 0, lo_open=True),
    "target_kl": lambda v: _number(v, 0, lo_open=True, none=True), "sde_sample_freq": lambda v: _integer(v, 1, (-1,)),
    "stats_window_size": lambda v: _integer(v, 1), "buffer_size": lambda v: _integer(v, 1),
    "learning_starts": lambda v: _integer(v, 0), "train_freq": _train_freq,
    "gradient_steps": lambda v: _integer(v, 1, (-1,)), "target_update_interval": lambda v: _integer(v, 1),
    "target_entropy": _auto_or_number(), "rollout_buffer_kwargs": _mapping, "replay_buffer_kwargs": _mapping,
}
_PPO_RULES = {"ent_coef": lambda v: _number(v, 0)}
_SAC_RULES = {"ent_coef": _auto_or_number(0)}


def _net_arch(v) -> None:
    def layers(x):
        return isinstance(x, list) and all(isinstance(n, int) and not isinstance(n, bool) and n >= 1 for n in x)

    if v is None or layers(v):
        return
    if isinstance(v, dict) and v and all(isinstance(k, str) for k in v) and all(layers(x) for x in v.values()):
        return
    raise _Problem(f"must be a list of layer widths (integers >= 1, e.g. [64, 64]) or a mapping of such lists "
                   f"(e.g. {{pi: [64], vf: [64]}}), got {v!r}")


def _activation(v) -> None:
    if v not in ACTIVATIONS:
        raise _Problem(f"must be one of {', '.join(ACTIVATIONS)}, got {v!r}")


_POLICY_RULES = {"net_arch": _net_arch, "activation_fn": _activation, "log_std_init": lambda v: _number(v),
                 "clip_mean": lambda v: _number(v, 0, lo_open=True), "n_critics": lambda v: _integer(v, 1),
                 "features_extractor_kwargs": _mapping, "optimizer_kwargs": _mapping}


def _by_default(default):
    """A rule from a keyword's default value: a bool wants a bool, an int an integer, a float a number."""
    if isinstance(default, bool):
        return _boolean
    if isinstance(default, int):
        return lambda v: _integer(v)
    if isinstance(default, float):
        return lambda v: _number(v)
    return lambda v: None


def _keywords(func, drop=()) -> dict:
    """{name: default} of a constructor's keyword arguments, without self, private ones and ``drop``."""
    return {k: p.default for k, p in inspect.signature(func).parameters.items()
            if k != "self" and not k.startswith("_") and k not in drop
            and p.kind not in (p.VAR_POSITIONAL, p.VAR_KEYWORD)}


def _unknown(key: str, known) -> str:
    close = difflib.get_close_matches(key, list(known), n=1)
    return ("unknown key" + (f" (did you mean {close[0]!r}?)" if close else "")
            + f"; known: {', '.join(sorted(known))}")


def hyperparam_keys(algo: str) -> dict:
    """{key: default} of what an algorithm's section may hold: the SB3 class's keyword arguments (less those
    owsc train sets and those that take Python objects), ``policy`` and ``normalize``."""
    from stable_baselines3 import PPO, SAC

    cls = {"ppo": PPO, "sac": SAC}[algo]
    keys = _keywords(cls.__init__, drop=set(SET_BY_TRAIN) | set(NOT_FROM_YAML) | {"policy"})
    return {"policy": "MlpPolicy", "normalize": False, **keys}


def hyperparam_problem(algo: str, key: str, value) -> str | None:
    """What is wrong with ``key: value`` in the ``algo`` section (the text after the key's name), or None."""
    from stable_baselines3 import PPO, SAC

    cls = {"ppo": PPO, "sac": SAC}[algo]
    try:
        if key in SET_BY_TRAIN:
            raise _Problem(f"is set by {SET_BY_TRAIN[key]}, not by the agent config")
        if key in NOT_FROM_YAML:
            raise _Problem("takes a Python object, which an agent config cannot give (strings are never evaluated)")
        known = hyperparam_keys(algo)
        if key not in known:
            raise _Problem(_unknown(key, known) + f" (SB3 {cls.__name__}'s keyword arguments, policy, normalize)")
        if key == "policy":
            if value not in POLICIES:
                raise _Problem(f"must be {' or '.join(POLICIES)} (the env's observation is a flat vector), got {value!r}")
        elif key == "normalize":
            if isinstance(value, bool):
                return None
            if not isinstance(value, dict):
                raise _Problem(f"must be true, false or a mapping of VecNormalize's keyword arguments, got {value!r}")
            from stable_baselines3.common.vec_env import VecNormalize

            vn = _keywords(VecNormalize.__init__, drop=("venv",))
            for k, v in value.items():
                if k not in vn:
                    raise _Problem(f"{_unknown(k, vn)} (VecNormalize's keyword arguments)", k)
                try:
                    ((lambda x: _number(x, 0, 1)) if k == "gamma" else _by_default(vn[k]))(v)
                except _Problem as e:
                    raise _Problem(str(e), k) from None
        elif key == "policy_kwargs":
            _mapping(value)
            pk = _keywords(cls.policy_aliases[POLICIES[0]].__init__, drop=NOT_FROM_YAML)
            for k, v in (value or {}).items():
                if k in NOT_FROM_YAML:
                    raise _Problem("takes a Python object, which an agent config cannot give", k)
                if k not in pk:
                    raise _Problem(f"{_unknown(k, pk)} (the keyword arguments of SB3 {cls.__name__}'s "
                                   f"{POLICIES[0]} that an agent config can give)", k)
                try:
                    _POLICY_RULES.get(k, _by_default(pk[k]))(v)
                except _Problem as e:
                    raise _Problem(str(e), k) from None
        else:
            rules = {**_RULES, **(_PPO_RULES if algo == "ppo" else _SAC_RULES)}
            rules.get(key, _by_default(known[key]))(value)
    except _Problem as e:
        return f"{key}{'' if e.sub is None else '.' + str(e.sub)}: {e}"
    return None


def check_hyperparams(algo: str, hyperparams, where: str) -> None:
    """ValueError ``where.KEY: ...`` for the first key of an algorithm's section that SB3 would refuse."""
    if not isinstance(hyperparams, dict):
        raise ValueError(f"{where} must be a mapping of SB3 {algo.upper()}'s keyword arguments, got {hyperparams!r}")
    for key, value in hyperparams.items():
        problem = hyperparam_problem(algo, str(key), value)
        if problem is not None:
            raise ValueError(f"{where}.{problem}")


def _env_problem(key: str, v) -> str | None:
    try:
        if key in ("control_interval_s", "episode_s", "angle_scale_rad"):
            _number(v, 0, lo_open=True)
        elif key == "warmup_s":
            _number(v, 0, none=True)
        elif key in ("nu_min", "nu_max"):
            _number(v, 0)
        elif key == "warm_phases":
            _integer(v, 1)
        elif key == "wave_phase_obs":
            _boolean(v)
        elif key == "damping_map" and v not in ("log", "linear"):
            raise _Problem(f"must be log or linear, got {v!r}")
    except _Problem as e:
        return str(e)
    return None


def load(path, algo: str, env_id: str = ENV_ID, *, check_algo: bool = True) -> dict:
    """The section of ``env_id`` in the agent config ``path``, with ``algo``'s hyperparameters under
    ``hyperparams``; ValueError naming the file and the key that is missing, unknown or of a bad value
    (the hyperparameters of ``algo`` are checked unless ``check_algo`` is false: for a command that only
    reads the env section)."""
    try:
        with open(path) as f:
            doc = yaml.safe_load(f)
    except yaml.YAMLError as e:
        mark = getattr(e, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
        raise ValueError(f"agent config {path}: not valid YAML{where}: {getattr(e, 'problem', None) or e}") from None
    except UnicodeDecodeError as e:
        raise ValueError(f"agent config {path}: not a text file ({e})") from None
    if doc is None:
        doc = {}
    if not isinstance(doc, dict):
        raise ValueError(f"agent config {path}: must be a mapping keyed by env id (e.g. {ENV_ID}:), got {doc!r}")
    if env_id not in doc:
        raise ValueError(f"agent config {path}: no section for env id {env_id!r} (has {sorted(map(str, doc))})")
    section = doc[env_id]
    if not isinstance(section, dict):
        raise ValueError(f"agent config {path}: {env_id} must be a mapping (env, n_envs, ..., ppo, sac), got {section!r}")
    if algo not in section:
        raise ValueError(f"agent config {path}: {env_id} has no {algo!r} hyperparameters")
    unknown = set(map(str, section)) - set(TOP_KEYS) - set(ALGOS)
    if unknown:
        raise ValueError(f"agent config {path}: unknown key(s) {sorted(unknown)} under {env_id} "
                         f"(known: {', '.join(TOP_KEYS + ALGOS)})")
    env = section.get("env") or {}
    if not isinstance(env, dict):
        raise ValueError(f"agent config {path}: {env_id}.env must be a mapping of env arguments, got {env!r}")
    env = dict(env)
    bad = set(map(str, env)) - set(ENV_KEYS)
    if bad:
        raise ValueError(f"agent config {path}: unknown env argument(s) {sorted(bad)} (known: {', '.join(ENV_KEYS)})")
    for key, value in env.items():
        problem = _env_problem(key, value)
        if problem is not None:
            raise ValueError(f"agent config {path}: {env_id}.env.{key}: {problem}")
    from owsc_env.tanks import check_arguments

    try:  # the env's own ranges (warmup_s > 0, a log map's nu_min > 0, nu_max > nu_min, ...)
        check_arguments(**{k: v for k, v in env.items() if k != "wave_phase_obs"})
    except ValueError as e:
        raise ValueError(f"agent config {path}: {env_id}.env: {e}") from None
    counts = {}
    for key, default in (("n_envs", 16), ("n_timesteps", 10000), ("checkpoint_steps", 10000)):
        value = section.get(key, default)
        if isinstance(value, float) and value.is_integer():  # e.g. !!float 1e5, as rl-baselines3-zoo writes counts
            value = int(value)
        if not (isinstance(value, int) and not isinstance(value, bool) and value >= 1):
            raise ValueError(f"agent config {path}: {env_id}.{key}: must be an integer >= 1, got {value!r}")
        counts[key] = value
    hyperparams = section[algo]
    if hyperparams is None:
        hyperparams = {}
    if not isinstance(hyperparams, dict):
        raise ValueError(f"agent config {path}: {env_id}.{algo} must be a mapping of SB3 {algo.upper()}'s keyword "
                         f"arguments, got {hyperparams!r}")
    if check_algo:
        check_hyperparams(algo, hyperparams, f"agent config {path}: {env_id}.{algo}")
    return {"source": str(Path(path)), "env": env, **counts, "hyperparams": dict(hyperparams)}


def sb3_kwargs(hyperparams: dict) -> tuple[str, dict, dict | None]:
    """(policy name, the SB3 class's keyword arguments, VecNormalize's keyword arguments or None)."""
    import torch.nn as nn

    hp = dict(hyperparams)
    policy = hp.pop("policy", "MlpPolicy")
    normalize = hp.pop("normalize", False)
    norm = None if not normalize else ({} if normalize is True else dict(normalize))
    pk = dict(hp.pop("policy_kwargs", {}) or {})
    if "activation_fn" in pk:
        name = pk["activation_fn"]
        if name not in ACTIVATIONS:
            raise ValueError(f"policy_kwargs.activation_fn must be one of {ACTIVATIONS}, got {name!r}")
        pk["activation_fn"] = {"tanh": nn.Tanh, "relu": nn.ReLU, "elu": nn.ELU, "leaky_relu": nn.LeakyReLU}[name]
    if pk:
        hp["policy_kwargs"] = pk
    if isinstance(hp.get("train_freq"), list):
        hp["train_freq"] = tuple(hp["train_freq"])
    return policy, hp, norm
