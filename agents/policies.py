"""Policies for the OWSC envs: ``policy(obs) -> actions`` for one env (1D obs) or a batch of tanks (2D).

ConstantDamping (the paper's linear PTO), TankGroups (one policy per group of tanks of a batch) and
SB3Policy (a model saved by ``owsc train``); the classical controllers are in agents.controllers.
"""

from __future__ import annotations

import numpy as np


class ConstantDamping:
    """Always the damping ``nu`` (N m s/rad per m; a scalar for every flap or one per flap).

    ``policy(obs)`` returns the env action for it: shape (flaps,) for an OWSCEnv observation (1D),
    (num_envs, flaps) for an OWSCVectorEnv batch (2D). A damping outside the env's [nu_min, nu_max]
    maps to the range's end (ValueError: the run would not be the damping asked for).
    """

    def __init__(self, nu, env):
        u = env.unwrapped
        self.damping_map = u.damping_map
        n_flaps = (u.single_action_space if hasattr(u, "single_action_space") else u.action_space).shape[0]
        self.damping = np.broadcast_to(np.asarray(nu, np.float64), (n_flaps,)).copy()
        lo, hi = self.damping_map.nu_min, self.damping_map.nu_max
        if not np.all(np.isfinite(self.damping)) or np.any(self.damping < lo * (1 - 1e-12)) or np.any(
                self.damping > hi * (1 + 1e-12)):
            raise ValueError(f"damping {nu!r} must lie in the env's range [{lo}, {hi}] N m s/rad per m")
        self.action = self.damping_map.to_action(self.damping).astype(np.float32)

    def __call__(self, obs) -> np.ndarray:
        obs = np.asarray(obs)
        return self.action.copy() if obs.ndim == 1 else np.tile(self.action, (obs.shape[0], 1))


class TankGroups:
    """Consecutive groups of tanks of one batch, each driven by its own policy: ``[(policy, tanks), ...]``.

    ``policy(obs (tanks, size))`` hands each policy its rows and stacks the actions; ``reset()`` resets
    the policies that keep state. The batch must have exactly the groups' total of tanks."""

    def __init__(self, groups):
        self.groups = [(p, int(k)) for p, k in groups]
        self.num_tanks = sum(k for _, k in self.groups)

    def reset(self) -> None:
        for p, _ in self.groups:
            if hasattr(p, "reset"):
                p.reset()

    def __call__(self, obs) -> np.ndarray:
        obs = np.asarray(obs)
        if obs.shape[0] != self.num_tanks:
            raise ValueError(f"the groups hold {self.num_tanks} tanks, the batch has {obs.shape[0]}")
        out, i = [], 0
        for p, k in self.groups:
            out.append(np.asarray(p(obs[i:i + k]), np.float32).reshape(k, -1))
            i += k
        return np.concatenate(out)


class SB3Policy:
    """A model saved by ``owsc train`` (PPO or SAC): deterministic ``predict`` on the observation, through
    the run's VecNormalize statistics where it saved them. ``path``: the run folder or a model .zip in it
    (e.g. a checkpoint). ``env_spec`` is the run's env section (config, overrides, env arguments)."""

    def __init__(self, path, device: str = "cpu"):
        import pickle

        from .run_folder import VECNORMALIZE, model_file, read_config, run_dir
        from .train import algo_class

        run = read_config(path)
        self.path = model_file(path)
        if not self.path.is_file():  # else SB3 looks for PATH.zip and names that
            raise FileNotFoundError(f"{path}: the run folder holds no model {self.path.name} (has its training "
                                    f"command finished?)")
        self.env_spec = run["env"]
        self.model = algo_class(run["agent"]["algo"]).load(self.path, device=device)
        self.normalizer = None
        stats = run_dir(path) / VECNORMALIZE
        if run["agent"].get("normalize") and stats.is_file():
            with open(stats, "rb") as f:
                self.normalizer = pickle.load(f)  # a VecNormalize without its env: enough to normalise
            self.normalizer.training = False

    def check_env(self, env) -> None:
        """ValueError where ``env``'s observation or action shape is not the model's."""
        u = env.unwrapped
        space = u.single_observation_space if hasattr(u, "single_observation_space") else u.observation_space
        act = u.single_action_space if hasattr(u, "single_action_space") else u.action_space
        if space.shape != self.model.observation_space.shape or act.shape != self.model.action_space.shape:
            raise ValueError(f"model {self.path} takes observations {self.model.observation_space.shape} and acts "
                             f"{self.model.action_space.shape}; the env has {space.shape} and {act.shape}")

    def __call__(self, obs) -> np.ndarray:
        obs = np.asarray(obs, np.float32)
        if self.normalizer is not None:
            obs = self.normalizer.normalize_obs(obs)
        action, _ = self.model.predict(obs, deterministic=True)
        return np.asarray(action, np.float32)
