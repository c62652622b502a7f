"""PhysicalDamping: drive an OWSC env with the PTO damping itself (N m s/rad per m) instead of [-1, 1]."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
from gymnasium import spaces


class PhysicalDamping(gym.ActionWrapper):
    """Actions are dampings nu per flap in [nu_min, nu_max] N m s/rad per m (the env's range; values
    outside it are clipped by the env, as its own actions are). For scripts and fixed-damping runs."""

    def __init__(self, env: gym.Env):
        super().__init__(env)
        self.damping_map = env.unwrapped.damping_map
        n = env.action_space.shape
        self.action_space = spaces.Box(np.float32(self.damping_map.nu_min), np.float32(self.damping_map.nu_max), n,
                                       np.float32)

    def action(self, damping):
        nu = np.asarray(damping, np.float64)
        if nu.shape != self.action_space.shape:
            raise ValueError(f"damping must have shape {self.action_space.shape} (N m s/rad per m, one per flap), "
                             f"got shape {nu.shape}")
        if not np.all(np.isfinite(nu)):
            raise ValueError(f"damping must be finite N m s/rad per m, got {damping!r}")
        return self.damping_map.to_action(nu).astype(np.float32)
