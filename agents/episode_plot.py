"""The figure of one evaluation: damping, flap angle, rate and absorbed energy against time (matplotlib)."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def plot_episode(rows: list[dict], n_flaps: int):
    """Rows of agents.evaluate's time series; one line per flap and episode."""
    panels = [("damping_{f}", "damping (N m s/rad per m)"), ("angle_{f}_rad", "angle (rad)"),
              ("rate_{f}_rad_s", "rate (rad/s)"), ("energy_{f}_j", "absorbed energy (J/m)")]
    fig, axes = plt.subplots(len(panels), 1, sharex=True, figsize=(8, 8))
    for episode in sorted({r["episode"] for r in rows}):
        ep = [r for r in rows if r["episode"] == episode]
        t = [r["t_s"] for r in ep]
        for ax, (key, label) in zip(axes, panels):
            for f in range(n_flaps):
                ax.plot(t, [r[key.format(f=f)] for r in ep], label=f"episode {episode}, flap {f}")
            ax.set_ylabel(label)
    axes[-1].set_xlabel("time since the warm start (s)")
    axes[0].legend(fontsize=7)
    return fig
