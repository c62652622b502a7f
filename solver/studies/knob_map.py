"""The speed-accuracy-stability map: one case run over the solver's knobs, one knob moved at a time.

    python benchmarks/knob_map.py --case flap --hdp 15 --device cuda --out OUT [--only NAME ...]
        [--max-wall-s 540] [--reference-power-w 18.65 --reference-theta-rad 0.375]
    python benchmarks/knob_map.py --case dam-break --dp 0.01 --device cuda --out OUT
    python benchmarks/knob_map.py --case standing-wave --dp 0.0125 --device cpu --out OUT
    python benchmarks/knob_map.py --case flap --out OUT --plot-only

``flap``: the WC4 single-flap case of the convergence series (configs/paper/wc4.yaml, one
rectangular flap, nu = 20, sealed hinge, sized tank) at ``--hdp``; each variant's error is that of
its mean absorbed power P_e and detrended angle amplitude against the converged estimate of the paper
configs' wave scheme (defaults: 18.65 W/m and 0.375 rad, its H/dp 20 run, benchmarks/RESULTS.md, "The new
scheme on the GPU"; the earlier scheme's were 16.0 W/m and 0.339 rad). ``dam-break``: the 2:1
column of configs/validation/dam_break.yaml at ``--dp``; its error is the largest relative error of
the surge front against Martin & Moyce (1952). ``standing-wave``: the closed tank of
configs/validation/standing_wave.yaml at ``--dp``; its error is that of the period against linear
theory, and its loss per period is kept beside it (issue 23). Each variant (``VARIANTS``: CFL, speed of sound,
integrator, density-diffusion variant and delta, shifting, artificial viscosity, kernel size, H/dp,
the scene's lengths in wavelengths, the neighbour-cell size) is an ordinary `owsc run` folder
OUT/<variant>/: a finished one is never repeated, an interrupted one resumes from its checkpoint, so
the map can be spread over several device calls of at most 10 minutes. A variant whose config is the
baseline's (``alpha-0`` on the paper configs, which already use alpha 0) is skipped with a note. A diverged variant is kept
with its cause, time and place and charted as a failure, never as numbers.

Writes OUT/results.csv and OUT/knob_map.png (error against wall time, failures marked).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from ..config import load_config
from ..running import output
from .speed_accuracy import run_folders

# (name, overrides) per case; "baseline" first. The flap case's scene keys are in wavelengths.
COMMON = [
    ("baseline", []),
    ("cfl-0.1", ["sph.cfl=0.1"]), ("cfl-0.3", ["sph.cfl=0.3"]), ("cfl-0.4", ["sph.cfl=0.4"]), ("cfl-0.6", ["sph.cfl=0.6"]),
    ("cfl-0.8", ["sph.cfl=0.8"]), ("cfl-1.0", ["sph.cfl=1.0"]),  # the standing wave degrades at 0.8 and fails at 1.0
    ("sound-5", ["sph.coef_sound=5"]), ("sound-20", ["sph.coef_sound=20"]),
    ("verlet", ["sph.integrator=verlet"]),
    ("ddt-fourtakas", ["sph.density_diffusion=fourtakas"]), ("ddt-molteni", ["sph.density_diffusion=molteni"]),
    ("delta-0", ["sph.delta=0"]), ("delta-0.05", ["sph.delta=0.05"]), ("delta-0.2", ["sph.delta=0.2"]),
    ("shifting-off", ["sph.shifting.enabled=false"]),
    ("alpha-0", ["sph.alpha_visc=0"]), ("alpha-0.01", ["sph.alpha_visc=0.01"]), ("alpha-0.03", ["sph.alpha_visc=0.03"]),
    ("coef_h-1.0", ["sph.coef_h=1.0"]), ("coef_h-1.6", ["sph.coef_h=1.6"]),
    ("cells-1", ["run.cells_per_support=1"]), ("cells-3", ["run.cells_per_support=3"]),
    ("visco-bound-0", ["sph.visco_bound_factor=0"]), ("gradient-in-force-pass", ["sph.density_gradient=in_force_pass"]),
    ("boundary-extrapolated", ["sph.boundary_density=extrapolated"]),
    ("boundary-continuity", ["sph.boundary_density=continuity"]),  # DBC, against a baseline --set to extrapolated walls
    ("shifting-fs-1.9", ["sph.shifting.free_surface_threshold=1.9"]),
    ("boundary-extrapolated-fs-1.9", ["sph.boundary_density=extrapolated", "sph.shifting.free_surface_threshold=1.9"]),
]
FLAP_ONLY = [
    ("hdp-10", ["waves.height_over_dp=10"]), ("hdp-12.5", ["waves.height_over_dp=12.5"]),  # (12.5/15)^3 = 0.58 of the cost
    ("hdp-20", ["waves.height_over_dp=20"]),
    ("paddle-to-flap-1.5L", ["waves.structure_distance_wavelengths=1.5"]),
    ("paddle-to-flap-1L", ["waves.structure_distance_wavelengths=1.0"]),
    ("flap-to-damping-0.5L", ["waves.structure_to_damping_wavelengths=0.5"]),
    ("damping-1L", ["waves.damping_length_wavelengths=1.0"]), ("damping-0.75L", ["waves.damping_length_wavelengths=0.75"]),
    # the paper configs' wave scheme undone one part at a time, then whole
    ("alpha-0.003", ["sph.alpha_visc=0.003"]), ("coef_h-1.3", ["sph.coef_h=1.3"]),
    ("shifting-fs-1.5", ["sph.shifting.free_surface_threshold=1.5"]),
    ("earlier-scheme", ["sph.alpha_visc=0.003", "sph.coef_h=1.3", "sph.shifting.free_surface_threshold=1.5"]),
]
VARIANTS = {"flap": COMMON + FLAP_ONLY, "dam-break": COMMON, "standing-wave": COMMON}


def base_config(case: str, hdp: float, dp: float, extra: list[str]):
    if case == "flap":
        return "configs/paper/wc4.yaml", ["flaps.count=1", "flaps.shape=rectangular", "pto.damping=[20]",
                                          "waves.sizing=sized", f"waves.height_over_dp={hdp}"] + extra
    if case == "standing-wave":
        return "configs/validation/standing_wave.yaml", [f"sph.dp={dp}"] + extra
    return "configs/validation/dam_break.yaml", [f"sph.dp={dp}"] + extra


def run_map(case: str, names: list[str], hdp: float, dp: float, device: str | None, out: Path, max_wall_s: float,
            extra: list[str]) -> None:
    variants = dict(VARIANTS[case])
    path, overrides = base_config(case, hdp, dp, extra)

    def config(name):
        return lambda: load_config(path, overrides + variants[name] + ["run.progress=false", "run.checkpoint_every_s=60"])

    baseline = config("baseline")()
    same = [n for n in names if n != "baseline" and config(n)() == baseline]
    if same:
        print(f"skipped, the same config as the baseline: {', '.join(same)}")
    run_folders(((out / name, config(name)) for name in names if name not in same), device, max_wall_s)


def row_of(case: str, name: str, folder: Path, reference: dict) -> dict:
    """One table row from a finished variant's summary (errors in %, None where it diverged)."""
    s = json.loads((folder / "summary.json").read_text())
    div = s.get("divergence") or {}
    row = {"variant": name, "wall_time_s": s["wall_time_s"], "particles": s["particles"], "steps": s["steps"],
           "sim_time_s": s.get("sim_time_s"), "particle_steps_per_s": s.get("particle_steps_per_s"),
           "device": s["device"], "diverged": bool(s.get("diverged")), "failure": div.get("reason") or div.get("message"),
           "failure_time_s": div.get("time_s"), "failure_place": div.get("position_m")}
    if row["diverged"]:
        return {**row, "error_pct": None, "power_w": None, "theta_rad": None, "theta_error_pct": None}
    if case == "flap":
        from .period_table import window_amplitude

        power, theta = s["mean_power_total_w"], window_amplitude(folder, s, 0)
        return {**row, "power_w": power, "theta_rad": theta,
                "error_pct": 100 * (power / reference["power_w"] - 1),
                "theta_error_pct": 100 * (theta / reference["theta_rad"] - 1)}
    if case == "standing-wave":
        err, loss = s.get("period_error"), s.get("decay_per_period")
        return {**row, "power_w": None, "theta_rad": None, "theta_error_pct": None,
                "error_pct": err and 100 * err, "loss_per_period_pct": loss and 100 * loss}
    mm = s.get("martin_moyce_max_abs_rel_error")  # absent where the run ends before the data's first point
    return {**row, "power_w": None, "theta_rad": None, "theta_error_pct": None, "error_pct": mm and 100 * mm}


def collect(case: str, out: Path, reference: dict) -> list[dict]:
    order = [n for n, _ in VARIANTS[case]]
    return [row_of(case, n, out / n, reference) for n in order if (out / n / "summary.json").is_file()]


def plot(out: Path, rows: list[dict], case: str) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        import matplotlib.ticker
    except ImportError:
        print("matplotlib is not installed: results.csv written, no figure")
        return
    fig, ax = plt.subplots(figsize=(7.0, 4.6))
    ok = [r for r in rows if not r["diverged"] and r["error_pct"] is not None]
    failed = [r for r in rows if r["diverged"]]
    top = max([abs(r["error_pct"]) for r in ok] + [1.0]) * 1.6
    for r in ok:
        colour = "tab:blue" if r["variant"] == "baseline" else "tab:grey"
        ax.plot(r["wall_time_s"], abs(r["error_pct"]), "o", color=colour)
        ax.annotate(r["variant"], (r["wall_time_s"], abs(r["error_pct"])), textcoords="offset points", xytext=(3, 3),
                    fontsize=6)
    for r in failed:
        ax.plot(r["wall_time_s"], top, "x", color="tab:red", ms=8)
        ax.annotate(f"{r['variant']}: {r['failure'] or 'diverged'}"[:40], (r["wall_time_s"], top), textcoords="offset points",
                    xytext=(3, -8), fontsize=6, color="tab:red")
    ax.axhline(2.0, color="grey", ls="--", lw=1)
    walls = [r["wall_time_s"] for r in rows if r["wall_time_s"]]
    if walls and max(walls) > 3 * min(walls):  # a log axis only where the times span one; plain numbers on its ticks
        ax.set_xscale("log")
        ax.xaxis.set_major_formatter(matplotlib.ticker.ScalarFormatter())
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel({"flap": "|P_e error| (%)", "standing-wave": "|period error| against linear theory (%)"}.get(
        case, "|surge-front error| against Martin & Moyce (%)"))
    ax.set_title(f"{case}: error against cost, one knob at a time ({rows[0]['device']}); x = failed", fontsize=9)
    ax.grid(True, which="both", alpha=0.3)
    output.write_png(out / "knob_map.png", fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--case", choices=sorted(VARIANTS), default="flap")
    ap.add_argument("--hdp", type=float, default=15.0, help="flap: H/dp of the baseline (default 15)")
    ap.add_argument("--dp", type=float, default=0.01, help="dam-break: particle spacing (m)")
    ap.add_argument("--only", nargs="+", default=None, metavar="VARIANT", help="run these variants (default all)")
    ap.add_argument("--device", default=None)
    ap.add_argument("--out", required=True)
    ap.add_argument("--max-wall-s", type=float, default=math.inf, help="start no new run after this many seconds")
    ap.add_argument("--reference-power-w", type=float, default=18.65)
    ap.add_argument("--reference-theta-rad", type=float, default=0.375)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="applied to every variant")
    ap.add_argument("--plot-only", action="store_true")
    a = ap.parse_args(argv)
    known = [n for n, _ in VARIANTS[a.case]]
    names = a.only or known
    unknown = [n for n in names if n not in known]
    if unknown:
        ap.error(f"argument --only: unknown variant(s) {', '.join(unknown)} (known: {', '.join(known)})")
    out = Path(a.out)
    if not a.plot_only:
        run_map(a.case, names, a.hdp, a.dp, a.device, out, a.max_wall_s, a.set)
    rows = collect(a.case, out, {"power_w": a.reference_power_w, "theta_rad": a.reference_theta_rad})
    if not rows:
        print("no finished runs yet")
        return 0
    output.write_csv(out / "results.csv", rows)
    plot(out, rows, a.case)
    for r in rows:
        err = ("DIVERGED " + str(r["failure"]) if r["diverged"] else
               "no error measure" if r["error_pct"] is None else f"{r['error_pct']:+.2f} %")
        print(f"{r['variant']:>24} {r['wall_time_s']:8.1f} s  {err}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
