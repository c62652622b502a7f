"""One line per wave run: the accuracy figures of a summary.json, then its height profile along the tank."""

import json
import sys

KEYS = ["particles", "steps", "wall_time_s", "particle_steps_per_s", "diverged", "wave_height_error",
        "wave_height_error_volume", "mean_level_structure_m", "mean_level_structure_volume_m",
        "wavelength_error", "reflection_coefficient", "second_harmonic_ratio", "analysis_periods",
        "height_loss_per_wavelength", "height_loss_per_wavelength_volume"]

for path in sys.argv[1:]:
    try:
        s = json.load(open(path))
    except OSError as err:
        print(path, "no summary:", err)
        continue
    name = path.rstrip("/").split("/")[-2]
    print(name, json.dumps({k: s.get(k) for k in KEYS}))
    p = s.get("profile")
    if p:
        H = s["wave_scene"]["height_m"]
        cells = [f"{x:.2f}:{h / H:.3f}/{hv / H:.3f}/{h2 / H:.3f}" for x, h, hv, h2 in
                 zip(p["x_m"], p["height_m"], p["height_volume_m"], p["second_harmonic_height_m"])]
        print(f"  profile x:H1/H(surface)/H1/H(volume)/H2/H  stokes H2/H {p['stokes_second_harmonic_height_m'] / H:.3f}:",
              " ".join(cells))
