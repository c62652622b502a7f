"""Flap I against flap II with the scheme's own loss between them taken out (issue 23, item 4).

A dual run's flap II meets the wave flap I left, after a wavelength or so of the flume's numerical
dissipation. The same tank without flaps measures that dissipation alone: its profile gauges (every L/4,
solver.flume.analysis) give the incident height at each flap's x, and (H_II / H_I)^2 is the share of the
power the scheme alone would leave flap II. Dividing flap II's power by it gives what flap II would
absorb from an undiminished wave; flap I is the better flap on its own merit only if it still beats that.
Driven by benchmarks/flap_pair_loss.py.
"""

import numpy as np


def pair_loss(dual: dict, flume: dict) -> dict:
    """The comparison from the two runs' summary.json dicts."""
    x_flaps = dual["wave_scene"]["flaps_x_m"]
    if len(x_flaps) != 2:
        raise ValueError(f"the dual run has {len(x_flaps)} flaps, not 2")
    prof = flume["profile"]
    xs = np.asarray(prof["x_m"])
    if not xs[0] <= min(x_flaps) <= max(x_flaps) <= xs[-1]:
        raise ValueError(f"the flume's profile gauges ({xs[0]:.2f}-{xs[-1]:.2f} m) do not span the flaps "
                         f"({x_flaps[0]:.2f}, {x_flaps[1]:.2f} m): raise its waves.structure_to_damping_wavelengths")
    p1, p2 = dual["mean_power_w"]
    out = {"flaps_x_m": x_flaps, "power_w": [p1, p2], "power_ratio_II_over_I": p2 / p1}
    # Both gauges of the flume: the surface crossing and the column's volume (solver.flume.gauges).
    for gauge, suffix in (("surface", ""), ("volume", "_volume")):
        h1, h2 = (float(np.interp(x, xs, prof[f"height{suffix}_m"])) for x in x_flaps)
        ratio = (h2 / h1) ** 2
        undiminished = p2 / ratio
        out[gauge] = {"height_at_flaps_m": [h1, h2], "power_ratio_II_over_I": ratio,
                      "power_II_undiminished_w": undiminished, "flap_I_better": p1 > undiminished,
                      "loss_per_wavelength": prof.get(f"height_loss_per_wavelength{suffix}")}
    return out
