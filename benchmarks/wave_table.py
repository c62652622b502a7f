"""Markdown accuracy table of wave runs without structure, from their summary.json files.

    python benchmarks/wave_table.py RUN_DIR [RUN_DIR ...]
"""

import json
import sys
from pathlib import Path

from solver.flume.wave_theory import stokes_wavelength


def main(argv: list[str]) -> int:
    print("| run | H/dp | dp (m) | particles | tank (m) | steps | wall (s) | device | H error (surface) | H error (volume) "
          "| L error (linear) | L error (Stokes, no return current) | reflection |")
    print("|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|")
    for folder in argv:
        s = json.loads((Path(folder) / "summary.json").read_text())
        sc = s["wave_scene"]
        # Phase slope over the profile gauges (L/2 to the damping zone) where the run has them, else the 3-gauge array.
        lam = s.get("wavelength_profile_m") or s["wavelength_m"]
        stokes = stokes_wavelength(sc["height_m"], sc["period_s"], sc["depth_m"], closed_flume=False)
        print(f"| {Path(folder).name} | {sc['height_m'] / sc['dp_m']:.0f} | {sc['dp_m']:.4f} | {s['particles']:,} "
              f"| {sc['tank_length_m']:.2f} | {s['steps']:,} | {s['wall_time_s']:.1f} | {s['device'].split('(')[-1].rstrip(')')} "
              f"| {100 * s['wave_height_error']:+.1f} % | {100 * s['wave_height_error_volume']:+.1f} % "
              f"| {100 * (lam / sc['wavelength_m'] - 1):+.1f} % | {100 * (lam / stokes - 1):+.1f} % "
              f"| {100 * s['reflection_coefficient']:.2f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
