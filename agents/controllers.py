"""Classical PTO controllers that need no learning: damping switched by the phase of the flap's motion.

A controller is a policy as in agents.policies: ``policy(obs) -> actions`` for an observation of one
env (1D, returns (flaps,)) or of a batch of tanks (2D, returns (tanks, flaps)), with ``reset()`` to
forget its state at an episode start. It reads the flap angle and rate in physical units from the
observation, whose entries the env documents by name (``observation_names``) and scale
(owsc_env.observation: angle / angle_scale_rad, rate / (angle_scale_rad omega)).
"""

from __future__ import annotations

import numpy as np


class SwitchedDamping:
    """Damping ``nu_out`` while the flap swings away from its mean angle, ``nu_back`` while it returns.

    The rule, per flap: with theta' = theta - theta_mean (rad) and Omega the rate (rad/s),
    nu = nu_out where theta' Omega > 0 (|theta'| growing), else nu_back (at theta' Omega = 0, the
    turning points and the crossing of the mean, nu_back). theta_mean follows the angle as an
    exponential moving average with time constant ``mean_time_s`` (s), started at the first angle of
    an episode, so that a flap that leans under the waves' drift is switched about its lean, not
    about upright. ``nu_out == nu_back`` is a constant damping; nu_out < nu_back lets the flap
    swing out freely and brakes its return (a declutching-like rule), nu_out > nu_back the reverse.
    A search over both (agents.search) picks the better order.

    ``layout``: the env's owsc_env.observation.ObservationLayout; ``damping_map``: its DampingMap
    (both dampings must lie in its range); ``control_interval_s``: the env's (s).
    """

    def __init__(self, nu_out: float, nu_back: float, layout, damping_map, control_interval_s: float,
                 mean_time_s: float):
        lo, hi = damping_map.nu_min, damping_map.nu_max
        for name, nu in (("nu_out", nu_out), ("nu_back", nu_back)):
            if not (np.isfinite(nu) and lo * (1 - 1e-12) <= nu <= hi * (1 + 1e-12)):
                raise ValueError(f"{name} = {nu!r} must lie in the env's range [{lo}, {hi}] N m s/rad per m")
        if not (np.isfinite(mean_time_s) and mean_time_s > 0):
            raise ValueError(f"mean_time_s must be finite and > 0 s, got {mean_time_s!r}")
        self.nu_out, self.nu_back = float(nu_out), float(nu_back)
        self.action_out, self.action_back = damping_map.to_action(np.array([nu_out, nu_back]))
        names = layout.names
        self.angle_idx = [names.index(f"angle_{f}") for f in range(layout.n_flaps)]
        self.rate_idx = [names.index(f"rate_{f}") for f in range(layout.n_flaps)]
        self.angle_scale_rad, self.rate_scale_rad_s = layout.angle_scale_rad, layout.rate_scale_rad_s
        self.blend = min(1.0, control_interval_s / mean_time_s)  # EMA weight of the newest angle
        self.mean_angle_rad = None

    @classmethod
    def for_env(cls, env, nu_out: float, nu_back: float, mean_periods: float = 1.0) -> "SwitchedDamping":
        """For an OWSCEnv or OWSCVectorEnv, the mean angle's time constant ``mean_periods`` wave periods."""
        tanks = env.unwrapped.tanks
        return cls(nu_out, nu_back, tanks.obs_layout, tanks.damping_map, tanks.control_interval_s,
                   mean_periods * tanks.scene.period_s)

    def reset(self) -> None:
        self.mean_angle_rad = None

    def angle_rate(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Angle (rad) and rate (rad/s) of each flap from an observation batch (tanks, size)."""
        return obs[:, self.angle_idx] * self.angle_scale_rad, obs[:, self.rate_idx] * self.rate_scale_rad_s

    def __call__(self, obs) -> np.ndarray:
        obs = np.asarray(obs, np.float64)
        batch = obs if obs.ndim == 2 else obs[None, :]
        angle, rate = self.angle_rate(batch)
        if self.mean_angle_rad is None or self.mean_angle_rad.shape != angle.shape:
            self.mean_angle_rad = angle.copy()
        else:
            self.mean_angle_rad += self.blend * (angle - self.mean_angle_rad)
        out = (angle - self.mean_angle_rad) * rate > 0
        action = np.where(out, self.action_out, self.action_back).astype(np.float32)
        return action if obs.ndim == 2 else action[0]
