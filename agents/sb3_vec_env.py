"""SB3 VecEnv adapter over OWSCVectorEnv: the batch of tanks as stable-baselines3 expects it.

Same-step reset (SB3's contract and OWSCVectorEnv's mode): a finished tank's ``done`` is True, its
info holds ``terminal_observation`` (the last observation of the episode) and ``TimeLimit.truncated``
(True: every OWSC episode ends by truncation), and the observation returned is the new episode's.
"""

from __future__ import annotations

import numpy as np
from stable_baselines3.common.vec_env import VecEnv


def unbatch_info(infos: dict, i: int) -> dict:
    """Tank ``i``'s entries of a Gymnasium vector info dict (keys whose ``_key`` mask is set for it)."""
    out = {}
    for key, value in infos.items():
        if key.startswith("_") or not infos.get(f"_{key}", np.ones(i + 1, bool))[i]:
            continue
        out[key] = unbatch_info(value, i) if isinstance(value, dict) else value[i]
    return out


class OWSCSB3VecEnv(VecEnv):
    """Wraps an :class:`owsc_env.OWSCVectorEnv`. ``seed(s)`` seeds its one generator with ``s`` at the next reset."""

    def __init__(self, venv):
        self.venv = venv
        super().__init__(venv.num_envs, venv.single_observation_space, venv.single_action_space)
        self.reset_infos = [{} for _ in range(self.num_envs)]
        self._actions = None

    def reset(self):
        obs, infos = self.venv.reset(seed=self._seeds[0])
        self.reset_infos = [unbatch_info(infos, i) for i in range(self.num_envs)]
        self._reset_seeds()
        self._reset_options()
        return obs

    def step_async(self, actions: np.ndarray) -> None:
        self._actions = np.asarray(actions).reshape(self.num_envs, -1)

    def step_wait(self):
        obs, rewards, terminated, truncated, infos = self.venv.step(self._actions)
        dones = terminated | truncated
        out = []
        for i in range(self.num_envs):
            if dones[i]:
                info = unbatch_info(infos["final_info"], i)
                info["terminal_observation"] = infos["final_obs"][i]
                self.reset_infos[i] = unbatch_info(infos, i)
            else:
                info = unbatch_info(infos, i)
            info["TimeLimit.truncated"] = bool(truncated[i] and not terminated[i])
            out.append(info)
        return obs, rewards.astype(np.float32), dones, out

    def close(self) -> None:
        self.venv.close()

    # One Simulator holds every tank, so attributes and methods belong to the batch, the same for each index.
    def get_attr(self, attr_name, indices=None):
        return [getattr(self.venv, attr_name) for _ in self._get_indices(indices)]

    def set_attr(self, attr_name, value, indices=None):
        setattr(self.venv, attr_name, value)

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        result = getattr(self.venv, method_name)(*method_args, **method_kwargs)
        return [result for _ in self._get_indices(indices)]

    def env_is_wrapped(self, wrapper_class, indices=None):
        return [False for _ in self._get_indices(indices)]
