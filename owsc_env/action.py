"""The env's action and the PTO damping it stands for (numpy only).

An action is one number per flap in [-1, 1]; :class:`DampingMap` turns it into a linear PTO damping
nu in [nu_min, nu_max] (N m s/rad per m of flap width) and back.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

DAMPING_MAPS = ("linear", "log")


def check_action(action, shape: tuple[int, ...], name: str = "action") -> np.ndarray:
    """``action`` as a float64 array of ``shape``; ValueError naming ``name`` if it has another shape
    or holds NaN/inf (an RL algorithm that emits NaN has a bug that clipping would hide)."""
    a = np.asarray(action, dtype=np.float64)
    if a.shape != shape:
        raise ValueError(f"{name} must have shape {shape} (one value in [-1, 1] per flap), got shape {a.shape}")
    if not np.all(np.isfinite(a)):
        raise ValueError(f"{name} must be finite, got {action!r}")
    return a


@dataclass(frozen=True)
class DampingMap:
    """Action a in [-1, 1] -> damping nu (N m s/rad per m).

    ``linear``: nu = nu_min + (a + 1) / 2 (nu_max - nu_min). ``log``: log nu is linear in a, so every
    factor of damping gets the same share of the action range (the useful range of a flap's damping
    spans orders of magnitude). Finite actions outside [-1, 1] are clipped to it.
    """

    nu_min: float
    nu_max: float
    kind: str = "log"

    def __post_init__(self):
        if self.kind not in DAMPING_MAPS:
            raise ValueError(f"damping_map must be one of {DAMPING_MAPS}, got {self.kind!r}")
        low = 0.0 if self.kind == "linear" else math.ulp(0.0)
        if not (math.isfinite(self.nu_min) and self.nu_min >= low):
            raise ValueError(f"nu_min must be finite and {'>= 0' if self.kind == 'linear' else '> 0 for a log map'} "
                             f"N m s/rad per m, got {self.nu_min!r}")
        if not (math.isfinite(self.nu_max) and self.nu_max > self.nu_min):
            raise ValueError(f"nu_max must be finite and > nu_min ({self.nu_min}), got {self.nu_max!r}")

    def to_damping(self, action: np.ndarray) -> np.ndarray:
        a = np.clip(np.asarray(action, np.float64), -1.0, 1.0)
        u = 0.5 * (a + 1.0)
        if self.kind == "linear":
            return self.nu_min + u * (self.nu_max - self.nu_min)
        return np.exp(math.log(self.nu_min) + u * (math.log(self.nu_max) - math.log(self.nu_min)))

    def to_action(self, damping) -> np.ndarray:
        """Inverse of :meth:`to_damping`, clipped to [-1, 1] (a damping outside the range maps to its end)."""
        nu = np.asarray(damping, np.float64)
        if self.kind == "linear":
            u = (nu - self.nu_min) / (self.nu_max - self.nu_min)
        else:
            u = (np.log(np.maximum(nu, self.nu_min)) - math.log(self.nu_min)) / (math.log(self.nu_max) - math.log(self.nu_min))
        return np.clip(2.0 * u - 1.0, -1.0, 1.0)
