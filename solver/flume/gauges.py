"""Wave gauges on a running simulator: free-surface elevation at fixed x in every tank (numpy side).

Each gauge samples the fluid colour function C = sum_j V_j W on a vertical line (the Warp kernel in
solver/core/kernels/gauges.py) and reads it two ways: ``surface``, the highest z where C crosses 1/2,
minus the still-water depth (as DualSPHysics' gauges), and ``volume``, the integral of C over the
column minus its value in the still water the gauges were created in (the water volume per unit
length; it does not rise when the free-surface particle layer loosens).
"""

from __future__ import annotations

import numpy as np


def surface_from_colour(z: np.ndarray, c: np.ndarray) -> float:
    """Highest z where the colour function crosses 1/2 (linear between samples); NaN if dry."""
    wet = np.nonzero(c >= 0.5)[0]
    if len(wet) == 0:
        return float("nan")
    i = wet[-1]
    if i + 1 >= len(z):
        return float(z[i])
    return float(z[i] + (c[i] - 0.5) / (c[i] - c[i + 1]) * (z[i + 1] - z[i]))


class WaveGauges:
    """Gauges at ``x_abs_m`` (absolute x, m). The rest column is read at creation unless given."""

    def __init__(self, sim, x_abs_m, rest_column: np.ndarray | None = None):
        self.sim = sim
        self.x_abs_m = [float(x) for x in x_abs_m]
        self.depth_m = sim.model.layout.water_depth_m
        self.rest_column = rest_column if rest_column is not None else self._columns()[2]

    def _columns(self):
        z, c = self.sim.gauge_columns(self.x_abs_m)
        return z, c, np.trapezoid(c, z, axis=2)

    def read(self) -> dict[str, np.ndarray]:
        """{"surface_m", "volume_m"}: elevations above the still water, arrays of shape (tanks, gauges)."""
        z, c, column = self._columns()
        surface = np.array([[surface_from_colour(z, cg) for cg in tank] for tank in c]) - self.depth_m
        return {"surface_m": surface, "volume_m": column - self.rest_column}
