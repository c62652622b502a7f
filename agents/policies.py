"""Fixed policies for the OWSC envs: the paper's linear PTO as a policy."""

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
