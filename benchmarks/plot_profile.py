"""Wave height along the tank from wave-run summaries: first and second harmonic against x / L.

    python benchmarks/plot_profile.py OUT.png RUN_DIR[=LABEL] [RUN_DIR[=LABEL] ...]

Each RUN_DIR is an `owsc run` folder of a `case: waves` run (its summary.json holds the profile).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from solver.running import output
def main(argv: list[str]) -> int:
    if len(argv) < 2:
        print(__doc__)
        return 2
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True)
    for arg in argv[1:]:
        folder, _, label = arg.partition("=")
        s = json.loads((Path(folder) / "summary.json").read_text())
        p, sc = s["profile"], s["wave_scene"]
        x = [v / sc["wavelength_m"] for v in p["x_m"]]
        H = sc["height_m"]
        line, = ax1.plot(x, [h / H for h in p["height_m"]], "o-", ms=3, label=label or Path(folder).name)
        ax1.plot(x, [h / H for h in p["height_volume_m"]], "s:", ms=2, color=line.get_color(), lw=0.8)
        ax2.plot(x, [h / H for h in p["second_harmonic_height_m"]], "o-", ms=3, color=line.get_color())
        ax2.axhline(p["stokes_second_harmonic_height_m"] / H, color=line.get_color(), lw=0.8, ls="--")
    ax1.axhline(1.0, color="k", lw=0.8)
    ax1.axhspan(0.95, 1.05, color="grey", alpha=0.15, lw=0)
    ax1.set_ylabel("H1 / H (surface; dotted: volume)")
    ax2.set_ylabel("H2 / H (dashed: Stokes bound)")
    ax2.set_xlabel("distance from the paddle x / L")
    ax1.axvline(2.0, color="grey", ls="--", lw=0.8)
    ax2.axvline(2.0, color="grey", ls="--", lw=0.8)
    ax1.legend(fontsize=7)
    for ax in (ax1, ax2):
        ax.grid(alpha=0.3)
    output.write_png(Path(argv[0]), fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
