"""Convergence and its price for one flap case: P_e and the angle amplitude against wall time.

    python benchmarks/flap_convergence.py --wc 4 --shape rectangular --damping 20 --hdp 10,15,20,30 \
        --sizing sized,experiment --device cuda --out benchmarks/results/flap_convergence_wc4 [--max-wall-s 540]

The paper's section 3.2 study, for a single flap: each run is `owsc run configs/paper/wcN.yaml`
with one flap of the given shape and PTO damping at the structure position, in OUT/<sizing>_hdp<X>/
(finished runs are skipped, interrupted ones resume from their checkpoint, as in speed_accuracy.py).
Writes OUT/results.csv and OUT/flap_convergence.png (three panels against wall time: mean absorbed
power P_e, angle amplitude, and the amplitude fitted beside a straight line, free of the lean's
drift), with a Richardson estimate (hollow marker, 'estimated') for each metric whose three finest
resolutions of a sizing are monotone.
"""

from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

from ..running import output
from .period_table import window_amplitude
from .speed_accuracy import finished_runs, hdp_list, richardson, run_series, sizing_list

# The plain amplitude fit takes in part of the lean's drift (solver.flume.analysis.harmonic_fit); the
# detrended one, fitted beside a straight line, is free of it. Both are charted.
# (results.csv column, axis label, the linear reference's column)
METRICS = (("mean_power_total_w", "P_e (W/m)", "linear_mean_power_total_w"),
           ("theta_amplitude_rad", "angle amplitude (rad)", "linear_theta_amplitude_rad"),
           ("theta_amplitude_detrended_rad", "amplitude, detrended (rad)", "linear_theta_amplitude_rad"))


def linear_reference(s: dict) -> dict:
    """The isolated-flap linear potential-flow values in a summary (solver.bodies.flap_theory.linear_response)."""
    ref = s.get("linear_theory_isolated_flap")
    if not ref:
        return {}
    return {"linear_mean_power_total_w": sum(r["mean_power_w"] for r in ref), "linear_theta_amplitude_rad": ref[0]["theta_amplitude_rad"]}


def collect(out: Path) -> list[dict]:
    rows = []
    for s, base, folder in finished_runs(out, "mean_power_total_w"):
        rows.append({**base, "mean_power_total_w": s["mean_power_total_w"], "theta_amplitude_rad": s["theta_amplitude_rad"][0],
                     "theta_amplitude_detrended_rad": window_amplitude(folder, s, 0),
                     "capture_factor": s["capture_factor"], "power_window_s": s["power_window_s"], "estimated": False,
                     **linear_reference(s)})
    for sizing in sorted({r["sizing"] for r in rows}):
        own = [r for r in rows if r["sizing"] == sizing and not r["estimated"]]
        est = {key: richardson([r["dp_m"] for r in own], [r[key] for r in own]) for key, _, _ in METRICS}
        if any(v is not None for v in est.values()):  # a metric without a monotone triple stays empty
            rows.append({"sizing": sizing, "height_over_dp": math.inf, "dp_m": 0.0, "tank_length_m": own[0]["tank_length_m"],
                         "device": "Richardson extrapolation", "estimated": True,
                         **{key: v and v[0] for key, v in est.items()}, **{f"{key}_order": v and v[1] for key, v in est.items()}})
    return rows


def plot(out: Path, rows: list[dict], title: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(METRICS), 1, figsize=(6.4, 2.9 * len(METRICS)), sharex=True)
    for ax, (key, label, lin_key) in zip(axes, METRICS):
        # Labels above the sized points and below the experiment ones: the two tanks often coincide.
        for sizing, colour, label_offset in (("sized", "tab:blue", (4, 4)), ("experiment", "tab:orange", (4, -10))):
            own = sorted((r for r in rows if r["sizing"] == sizing and not r["estimated"]), key=lambda r: r["wall_time_s"])
            if not own:
                continue
            ax.plot([r["wall_time_s"] for r in own], [r[key] for r in own], "o-", color=colour,
                    label=f"{sizing} tank ({own[0]['tank_length_m']:.1f} m)")
            for r in own:
                ax.annotate(f"H/dp {r['height_over_dp']:g}", (r["wall_time_s"], r[key]), textcoords="offset points",
                            xytext=label_offset, fontsize=7)
            for r in (r for r in rows if r["sizing"] == sizing and r["estimated"] and r[key] is not None):
                ax.plot([own[-1]["wall_time_s"]], [r[key]], "o", mfc="none", color=colour, label=f"{sizing}: Richardson estimate")
        lin = next((r.get(lin_key) for r in rows if r.get(lin_key) is not None), None)
        if lin is not None:
            ax.axhline(lin, color="k", ls=":", lw=1, label="linear potential flow (no viscous losses)")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.axvline(4 * 3600, color="grey", ls="--", lw=1)
    axes[0].legend(fontsize=7)
    axes[0].set_title(title, fontsize=9)
    axes[-1].set_xscale("log")
    axes[-1].set_xlabel("wall time (s)  [dashed: the paper's 4 h at dp 0.002 m, RTX 3090]")
    output.write_png(out / "flap_convergence.png", fig)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--wc", type=int, default=4, choices=range(1, 7))
    ap.add_argument("--shape", default="rectangular")
    ap.add_argument("--damping", type=float, default=20.0, help="PTO damping, N m s/rad per m")
    ap.add_argument("--hdp", type=hdp_list, default="10,15,20", help="H/dp values, coarse to fine")
    ap.add_argument("--sizing", type=sizing_list, default="sized,experiment")
    ap.add_argument("--device", default=None)
    ap.add_argument("--out", required=True)
    ap.add_argument("--max-wall-s", type=float, default=math.inf)
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    ap.add_argument("--plot-only", action="store_true")
    a = ap.parse_args(argv)
    out = Path(a.out)
    extra = ["flaps.count=1", f"flaps.shape={a.shape}", f"pto.damping={a.damping}"] + a.set
    if not a.plot_only:
        run_series(a.wc, a.hdp, a.sizing, a.device, out, a.max_wall_s, extra)
    rows = collect(out)
    if not rows:
        print("no finished runs yet")
        return 0
    output.write_csv(out / "results.csv", rows)
    plot(out, rows, f"WC{a.wc}, {a.shape}, nu = {a.damping:g}: convergence against cost ({rows[0]['device']})")
    for r in rows:
        print({k: r.get(k) for k in ("sizing", "height_over_dp", "wall_time_s", "mean_power_total_w", "theta_amplitude_rad",
                                     "theta_amplitude_detrended_rad",
                                     "linear_mean_power_total_w", "linear_theta_amplitude_rad", "estimated")})
    return 0


if __name__ == "__main__":
    sys.exit(main())
