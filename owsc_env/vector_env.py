"""OWSCVectorEnv: ``num_envs`` independent tanks of one flap scene in one Simulator (Gymnasium VectorEnv)."""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from .tanks import TankBatch, as_number


class OWSCVectorEnv(VectorEnv):
    """``num_envs`` copies of :class:`owsc_env.env.OWSCEnv` (same arguments, same action, observation,
    reward and info per tank) advanced together: one ``set_pto_damping`` and one ``advance_to`` of
    the batch per step, each tank on its own clock to its own end time.

    Actions: (num_envs, flaps) in [-1, 1]. Each tank starts from its own warm-start phase drawn with
    ``self.np_random``.

    Autoreset: ``AutoresetMode.SAME_STEP`` (``metadata["autoreset_mode"]``). A tank whose episode ends
    (time limit or divergence) is restored from the warm-start cache in the same ``step`` call, alone;
    the observation returned for it is its new episode's first one, and its last observation and
    step info are in ``infos["final_obs"][i]`` and ``infos["final_info"]`` (masks ``_final_obs`` and
    ``_final_info``), as Gymnasium 1.x's SyncVectorEnv does in this mode. The other keys of
    ``infos`` are the step info of the tanks that go on and the reset info of those just reset, each
    with its Gymnasium ``_key`` mask. A diverged tank is reported there (``final_info["diverged"]``,
    ``final_info["divergence"]``) and leaves the other tanks untouched.

    Also made by ``gymnasium.make_vec("owsc_env/OWSC-v0", num_envs=N, config=...)``.
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}

    def __init__(self, config, num_envs: int = 4, overrides=(), control_interval_s: float = 0.1,
                 episode_s: float = 20.0, nu_min: float = 1.0, nu_max: float = 100.0, damping_map: str = "log",
                 warm_phases: int = 8, warmup_s: float | None = None, cache_dir=None, wave_phase_obs: bool = False,
                 angle_scale_rad: float = 0.5, device: str | None = None, render_mode: str | None = None):
        count = as_number("num_envs", num_envs)
        if not math.isfinite(count) or int(count) != count or count < 1:
            raise ValueError(f"num_envs must be an integer >= 1, got {num_envs!r}")
        if render_mode is not None:
            raise ValueError(f"render_mode: OWSCVectorEnv does not render (use OWSCEnv), got {render_mode!r}")
        self.tanks = TankBatch(config, overrides, tanks=int(num_envs), control_interval_s=control_interval_s,
                               episode_s=episode_s, device=device, nu_min=nu_min, nu_max=nu_max,
                               damping_map=damping_map, warm_phases=warm_phases, warmup_s=warmup_s,
                               cache_dir=cache_dir, wave_phase_obs=wave_phase_obs, angle_scale_rad=angle_scale_rad)
        self.num_envs = int(num_envs)
        self.sim = self.tanks.sim
        self.damping_map = self.tanks.damping_map
        self.clean_window_s = self.tanks.clean_window_s
        self.observation_names = self.tanks.obs_layout.names
        self.single_action_space = spaces.Box(-1.0, 1.0, (self.tanks.n_flaps,), np.float32)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.single_observation_space = self.tanks.obs_layout.space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)

    def _phases(self, n: int) -> np.ndarray:
        return self.np_random.integers(len(self.tanks.warm.times_s), size=n)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """``options={"warm_phase": k}`` starts every tank from warm phase k, ``{"warm_phase": [k0, k1, ...]}``
        tank i from k_i (a comparison on identical starts); without it each tank's phase is drawn."""
        super().reset(seed=seed, options=options)
        phases = self._phases(self.num_envs)
        if options and "warm_phase" in options:
            phases = self.tanks.chosen_phases(options["warm_phase"], self.num_envs)
        infos: dict = {}
        for i, info in enumerate(self.tanks.reset_tanks(np.arange(self.num_envs), phases)):
            infos = self._add_info(infos, info, i)
        return self.tanks.obs.copy(), infos

    def step(self, actions):
        obs, reward, truncated, step_infos = self.tanks.step(actions, name="actions")
        done = np.nonzero(truncated)[0]
        infos: dict = {}
        for i in done:
            infos = self._add_info(infos, {"final_obs": obs[i].copy(), "final_info": step_infos[i]}, int(i))
        reset_infos = dict(zip(done, self.tanks.reset_tanks(done, self._phases(len(done))))) if len(done) else {}
        for i in range(self.num_envs):
            infos = self._add_info(infos, reset_infos.get(i, step_infos[i]), i)
        terminated = np.zeros(self.num_envs, bool)  # no terminal state: episodes end by truncation
        return self.tanks.obs.copy(), reward, terminated, truncated, infos
