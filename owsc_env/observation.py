"""The observation vector: which entries, in which order, scaled by what (numpy only).

Every entry is a dimensionless number of order one, clipped to [-OBS_CLIP, OBS_CLIP] so that the
observation space is bounded (a flap pinned at an end stop or a breaking crest may read large).
"""

from __future__ import annotations

import math

import numpy as np
from gymnasium import spaces

OBS_CLIP = 10.0


class ObservationLayout:
    """Builds observations of shape (tanks, size) float32 from the flap, gauge and action arrays.

    Order: angle of each flap / angle_scale_rad; rate of each flap / (angle_scale_rad * omega)
    with omega = 2 pi / T; volume elevation at each gauge / (H / 2); the damping in force of each
    flap as its action value in [-1, 1]; with ``wave_phase`` sin and cos of the paddle's phase
    omega t + phi_0 (its first harmonic).
    """

    def __init__(self, n_flaps: int, n_gauges: int, period_s: float, height_m: float, angle_scale_rad: float,
                 wave_phase: bool):
        if not (math.isfinite(angle_scale_rad) and angle_scale_rad > 0):
            raise ValueError(f"angle_scale_rad must be finite and > 0 rad, got {angle_scale_rad!r}")
        self.n_flaps, self.n_gauges, self.wave_phase = n_flaps, n_gauges, wave_phase
        self.angle_scale_rad = angle_scale_rad
        self.rate_scale_rad_s = angle_scale_rad * 2 * math.pi / period_s
        self.eta_scale_m = height_m / 2
        self.names = ([f"angle_{i}" for i in range(n_flaps)] + [f"rate_{i}" for i in range(n_flaps)]
                      + [f"eta_{g}" for g in range(n_gauges)] + [f"damping_action_{i}" for i in range(n_flaps)]
                      + (["wave_phase_sin", "wave_phase_cos"] if wave_phase else []))
        self.size = len(self.names)
        self.space = spaces.Box(-OBS_CLIP, OBS_CLIP, (self.size,), np.float32)

    def build(self, angle_rad, omega_rad_s, eta_m, action, paddle_phase_rad) -> np.ndarray:
        """angle, omega, action: (tanks, flaps); eta: (tanks, gauges); paddle phase: (tanks,) rad."""
        parts = [np.asarray(angle_rad) / self.angle_scale_rad, np.asarray(omega_rad_s) / self.rate_scale_rad_s,
                 np.asarray(eta_m) / self.eta_scale_m, np.asarray(action)]
        if self.wave_phase:
            phase = np.asarray(paddle_phase_rad)[:, None]
            parts += [np.sin(phase), np.cos(phase)]
        obs = np.concatenate(parts, axis=1).astype(np.float32)
        # NaN stays NaN through clip: the caller spots it and treats the tank as diverged.
        return np.clip(obs, -OBS_CLIP, OBS_CLIP)
