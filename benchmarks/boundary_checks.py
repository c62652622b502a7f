"""The dam break and still-water checks of the test suite with each boundary density (CPU).

    python benchmarks/boundary_checks.py dam|still|waves [OUT_DIR] [KEY=VALUE ...]

Runs the scenes of the tests with sph.boundary_density = continuity (DBC) and extrapolated and prints
what the tests assert: the surge front's relative error against Martin & Moyce (1952), the hydrostatic
pressure error and the largest displacement in the second after settling (tests/helpers.py), or for
the coarse flume of tests/test_waves_run.py (H/dp 2), run to 10 s so that the gauges from L/2 on have
whole periods, the height error, the incident wave's loss per wavelength and the reflection.
KEY=VALUE: further config overrides for both runs (e.g. sph.shifting.free_surface_threshold=1.9).
"""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from helpers import dam_break, hydrostatic  # noqa: E402
from test_waves_run import CFG as COARSE_WAVES  # noqa: E402

from solver.config import load_config  # noqa: E402
from solver.running.runner import run_case  # noqa: E402


def main(which: str, out: Path, extra: list[str]):
    for mode in ("continuity", "extrapolated"):
        o = [f"sph.boundary_density={mode}", *extra]
        if which == "dam":
            s = run_case(dam_break("run.duration_s=0.26", *o), out / f"dam_{mode}")
            print(f"{mode:13s} diverged {s['diverged']}  front error against Martin & Moyce:",
                  " ".join(f"{r['rel_error']:+.1%}" for r in s["martin_moyce"]), flush=True)
        elif which == "waves":
            s = run_case(load_config(None, COARSE_WAVES + ["run.duration_s=10", *o]), out / f"waves_{mode}")
            print(f"{mode:13s} diverged {s['diverged']}  height error {s['wave_height_error']:+.1%}  loss per wavelength "
                  f"{s['height_loss_per_wavelength']:.1%} (volume gauges {s['height_loss_per_wavelength_volume']:.1%})"
                  f"  reflection {s['reflection_coefficient']:.3f}", flush=True)
        else:
            s = run_case(hydrostatic(*o), out / f"still_{mode}")
            print(f"{mode:13s} diverged {s['diverged']}  pressure error max {s['pressure_error_max']:.2%}"
                  f"  largest displacement after settling {s['max_displacement_after_settling_dp']:.3f} dp", flush=True)


if __name__ == "__main__":
    if len(sys.argv) < 2 or sys.argv[1] not in ("dam", "still", "waves"):
        sys.exit("usage: python benchmarks/boundary_checks.py dam|still|waves [OUT_DIR] [KEY=VALUE ...]")
    main(sys.argv[1], Path(sys.argv[2] if len(sys.argv) > 2 else "runs/boundary_checks"), sys.argv[3:])
