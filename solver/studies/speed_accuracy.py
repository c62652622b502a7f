"""Speed against accuracy for one wave condition: a resolution series in the sized and the full tank.

    python benchmarks/speed_accuracy.py --wc 4 --hdp 10,15,20,30 --sizing sized,experiment \
        --device cuda --out benchmarks/results/speed_accuracy_wc4 [--max-wall-s 540]

Each run lives in OUT/<sizing>_hdp<H/dp>/ as an ordinary `owsc run` folder. A finished run
(summary.json present) is never repeated; an interrupted one resumes from its checkpoint, so the
sweep can be spread over several device calls. After the runs the script writes OUT/results.csv
and OUT/speed_accuracy.png: |wave-height error at the structure| against wall time. Where three or
more resolutions of one sizing exist, the height is Richardson-extrapolated from the three finest
and the extrapolated point is marked (hollow marker, 'estimated' in the table).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

from ..running import output
from ..config import load_config
from ..errors import RunStopped, SimulationDiverged
from ..running.runner import CHECKPOINT, run_case


def run_folders(jobs, device: str | None, max_wall_s: float) -> None:
    """Runs each (folder, make_config) of ``jobs`` in turn as an ordinary run folder: a finished one
    (summary.json) is skipped, an interrupted one resumes from its checkpoint, a diverged one keeps
    its summary and the series goes on; SIGTERM (RunStopped) or ``max_wall_s`` ends the series, to be
    rerun. Shared by the study series (speed_accuracy, flap_convergence, knob_map)."""
    t0 = time.perf_counter()
    for folder, make_config in jobs:
        if (folder / "summary.json").is_file():
            continue
        if time.perf_counter() - t0 > max_wall_s:
            print(f"stopping before {folder.name}: --max-wall-s {max_wall_s} reached (rerun to continue)")
            return
        resume = (folder / CHECKPOINT).is_file()
        folder.mkdir(parents=True, exist_ok=True)
        cfg = make_config()
        print(f"{'resuming' if resume else 'running'} {folder.name}", flush=True)
        try:
            run_case(cfg, folder, device=device, resume=resume)
        except SimulationDiverged as exc:
            print(f"{folder.name}: {exc}")
        except RunStopped as exc:
            print(f"{folder.name}: {exc}; rerun the series to continue")
            return


def run_series(wc: int, hdps: list[float], sizings: list[str], device: str | None, out: Path,
               max_wall_s: float, extra: list[str]) -> None:
    def config(sizing, hdp):
        return lambda: load_config(f"configs/paper/wc{wc}.yaml", [f"waves.sizing={sizing}", f"waves.height_over_dp={hdp}",
                                                                  "run.progress=false", "run.checkpoint_every_s=60"] + extra)

    run_folders(((out / f"{sizing}_hdp{hdp:g}", config(sizing, hdp)) for sizing in sizings for hdp in hdps),
                device, max_wall_s)


def richardson(dps: list[float], values: list[float]) -> tuple[float, float] | None:
    """Value at dp -> 0 and observed order p from the three finest points, f(h) = f0 + C h^p.

    The spacings need not have a constant ratio: p solves (f3 - f2)/(f2 - f1) = (h3^p - h2^p)/(h2^p - h1^p)
    by bisection. Returns None where the three points are not monotone (no asymptotic range).
    """
    if len(dps) < 3:
        return None
    (h1, f1), (h2, f2), (h3, f3) = sorted(zip(dps, values))[:3]  # finest first
    if (f2 - f1) == 0 or (f3 - f2) / (f2 - f1) <= 0:
        return None
    target = (f3 - f2) / (f2 - f1)
    ratio = lambda p: (h3**p - h2**p) / (h2**p - h1**p)  # increases with p
    lo, hi = 0.05, 12.0
    if not ratio(lo) <= target <= ratio(hi):
        return None
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ratio(mid) < target else (lo, mid)
    p = 0.5 * (lo + hi)
    c = (f2 - f1) / (h2**p - h1**p)
    return f1 - c * h1**p, p


def finished_runs(out: Path, required_key: str):
    """(summary, the row fields every sweep shares, run folder) of each finished, healthy run under
    OUT/<sizing>_hdp<X>/."""
    for summ in sorted(out.glob("*_hdp*/summary.json")):
        s = json.loads(summ.read_text())
        if s.get("diverged") or required_key not in s:
            continue
        sc = s["wave_scene"]
        yield s, {"sizing": summ.parent.name.split("_hdp")[0], "height_over_dp": sc["height_m"] / sc["dp_m"],
                  "dp_m": sc["dp_m"], "tank_length_m": sc["tank_length_m"], "particles": s["particles"],
                  "steps": s["steps"], "wall_time_s": s["wall_time_s"], "device": s["device"]}, summ.parent


def collect(out: Path) -> list[dict]:
    rows = []
    for s, base, _ in finished_runs(out, "wave_height_structure_m"):
        sc = s["wave_scene"]
        rows.append({**base, "wave_height_m": s["wave_height_structure_m"], "target_height_m": sc["height_m"],
                     "height_error": s["wave_height_error"], "wavelength_error": s.get("wavelength_error"),
                     "reflection_coefficient": s.get("reflection_coefficient"), "estimated": False})
    for sizing in sorted({r["sizing"] for r in rows}):
        own = [r for r in rows if r["sizing"] == sizing and not r["estimated"]]
        est = richardson([r["dp_m"] for r in own], [r["wave_height_m"] for r in own])
        if est is not None:
            h, p = est
            target = own[0]["target_height_m"]
            rows.append({"sizing": sizing, "height_over_dp": math.inf, "dp_m": 0.0, "tank_length_m": own[0]["tank_length_m"],
                         "particles": None, "steps": None, "wall_time_s": None, "device": "Richardson extrapolation",
                         "wave_height_m": h, "target_height_m": target, "height_error": h / target - 1,
                         "wavelength_error": None, "reflection_coefficient": None, "estimated": True,
                         "observed_order": p})
    return rows


def write_table(out: Path, rows: list[dict]) -> None:
    output.write_csv(out / "results.csv", rows)


def plot(out: Path, rows: list[dict], wc: int) -> None:
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib is not installed: results.csv written, no figure")
        return
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    for sizing, colour in (("sized", "tab:blue"), ("experiment", "tab:orange"), ("fixed", "tab:green")):
        own = sorted((r for r in rows if r["sizing"] == sizing and not r["estimated"]), key=lambda r: r["wall_time_s"])
        if not own:
            continue
        ax.plot([r["wall_time_s"] for r in own], [abs(r["height_error"]) * 100 for r in own], "o-", color=colour,
                label=f"{sizing} tank ({own[0]['tank_length_m']:.1f} m)")
        for r in own:
            ax.annotate(f"H/dp {r['height_over_dp']:g}", (r["wall_time_s"], abs(r["height_error"]) * 100),
                        textcoords="offset points", xytext=(4, 4), fontsize=7)
        est = [r for r in rows if r["sizing"] == sizing and r["estimated"]]
        for r in est:
            ax.axhline(abs(r["height_error"]) * 100, color=colour, ls=":", lw=1)
            ax.plot([own[-1]["wall_time_s"]], [abs(r["height_error"]) * 100], "o", mfc="none", color=colour,
                    label=f"{sizing}: Richardson estimate (dp -> 0)")
    ax.axvline(4 * 3600, color="grey", ls="--", lw=1)
    ax.text(4 * 3600, ax.get_ylim()[1] * 0.95, " paper: 4 h at dp 0.002 m\n (RTX 3090)", fontsize=7, va="top")
    ax.set_xscale("log")
    ax.set_xlabel("wall time (s)")
    ax.set_ylabel("|wave height error at the structure| (%)")
    ax.set_title(f"WC{wc}: accuracy against cost ({rows[0]['device']})", fontsize=9)
    ax.legend(fontsize=7)
    ax.grid(True, which="both", alpha=0.3)
    output.write_png(out / "speed_accuracy.png", fig)


def hdp_list(text: str) -> list[float]:
    """argparse type of --hdp: comma-separated positive H/dp values."""
    try:
        values = [float(x) for x in text.split(",")]
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected numbers like 10,15,20, got {text!r}") from None
    if any(v <= 0 for v in values):
        raise argparse.ArgumentTypeError(f"H/dp values must be positive, got {text!r}")
    return values


def sizing_list(text: str) -> list[str]:
    """argparse type of --sizing: comma-separated tank sizings."""
    values = text.split(",")
    for v in values:
        if v not in ("sized", "experiment", "fixed"):
            raise argparse.ArgumentTypeError(f"unknown sizing {v!r} (sized, experiment or fixed)")
    return values


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wc", type=int, default=4, choices=range(1, 7))
    ap.add_argument("--hdp", type=hdp_list, default="10,15,20", help="H/dp values, coarse to fine")
    ap.add_argument("--sizing", type=sizing_list, default="sized,experiment")
    ap.add_argument("--device", default=None)
    ap.add_argument("--out", required=True)
    ap.add_argument("--max-wall-s", type=float, default=math.inf, help="start no new run after this many seconds")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--plot-only", action="store_true")
    a = ap.parse_args(argv)
    out = Path(a.out)
    if not a.plot_only:
        run_series(a.wc, a.hdp, a.sizing, a.device, out, a.max_wall_s, a.set)
    rows = collect(out)
    if not rows:
        print("no finished runs yet")
        return 0
    write_table(out, rows)
    plot(out, rows, a.wc)
    for r in rows:
        print({k: r[k] for k in ("sizing", "height_over_dp", "particles", "wall_time_s", "height_error", "estimated")})
    return 0


if __name__ == "__main__":
    sys.exit(main())
