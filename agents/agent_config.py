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
"""

from __future__ import annotations

from pathlib import Path

import yaml

ENV_ID = "owsc_env/OWSC-v0"
ACTIVATIONS = ("tanh", "relu", "elu", "leaky_relu")
ENV_KEYS = ("control_interval_s", "episode_s", "nu_min", "nu_max", "damping_map", "warm_phases", "warmup_s",
            "wave_phase_obs", "angle_scale_rad")
TOP_KEYS = ("env", "n_envs", "n_timesteps", "checkpoint_steps")


def load(path, algo: str, env_id: str = ENV_ID) -> dict:
    """The section of ``env_id`` in the agent config ``path``, with ``algo``'s hyperparameters under
    ``hyperparams``; ValueError naming the file and the key that is missing or unknown."""
    with open(path) as f:
        doc = yaml.safe_load(f) or {}
    if env_id not in doc:
        raise ValueError(f"agent config {path}: no section for env id {env_id!r} (has {sorted(doc)})")
    section = doc[env_id]
    if algo not in section:
        raise ValueError(f"agent config {path}: {env_id} has no {algo!r} hyperparameters")
    unknown = set(section) - set(TOP_KEYS) - {"ppo", "sac"}
    if unknown:
        raise ValueError(f"agent config {path}: unknown key(s) {sorted(unknown)} under {env_id}")
    env = dict(section.get("env") or {})
    bad = set(env) - set(ENV_KEYS)
    if bad:
        raise ValueError(f"agent config {path}: unknown env argument(s) {sorted(bad)} (known: {', '.join(ENV_KEYS)})")
    return {"source": str(Path(path)), "env": env, "n_envs": int(section.get("n_envs", 16)),
            "n_timesteps": int(section.get("n_timesteps", 10000)),
            "checkpoint_steps": int(section.get("checkpoint_steps", 10000)), "hyperparams": dict(section[algo])}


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
