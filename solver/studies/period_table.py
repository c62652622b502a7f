"""Power and angle amplitude of flap runs, wave period by wave period, as a Markdown table.

    python benchmarks/period_table.py RUN_DIR [RUN_DIR ...] [--flap 0] [--last 5] [--csv OUT.csv]

Each RUN_DIR holds config.yaml and timeseries.csv of a waves run with flaps, finished or still going
(a run resumed across device calls is read on the same periods as a finished one). The periods end at
the run's duration, where the summary's power window ends (solver.bodies.flap_power.period_table). Power is
the rise of the absorbed-energy counter over a period (W/m), the amplitude a first-harmonic fit of
the angle over that period beside a straight line (rad), so the lean's drift does not leak into it.
A last row compares the last two runs, period by period. For finished runs a line follows with the
summary's window amplitude and the same fit with the straight line beside it; with two or more
finished runs a last line gives the spread of their window power and amplitude (for runs of one
config with a tiny perturbation, e.g. of sph.cfl, the run-to-run band a resolution change must beat).
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

from ..running import output
from ..config import load_config
from ..bodies.flap_power import angle_amplitudes, period_table
from ..scene.build import resolve_wave_scene


def read_run(run: Path, flap: int) -> tuple[float, float, dict[str, np.ndarray]]:
    """(wave period in s, run duration in s, time series of flap ``flap``: t_s, theta_rad, energy_j)."""
    cfg, scene = resolve_wave_scene(load_config(run / "config.yaml"))
    needed = {"t_s": "t_s", "theta_rad": f"theta_{flap}_rad", "energy_j": f"energy_{flap}_j"}
    try:
        cols = output.read_csv_columns(run / "timeseries.csv", list(needed.values()))
    except ValueError as exc:
        raise ValueError(f"{exc} (is there a flap {flap}?)") from None
    return scene.period_s, cfg.run.duration_s, {k: cols[c] for k, c in needed.items()}


def run_periods(run: Path, flap: int) -> list[dict]:
    """period_table rows of flap ``flap`` of one run folder."""
    period_s, duration_s, ts = read_run(run, flap)
    return period_table(ts["t_s"], ts["theta_rad"], ts["energy_j"], period_s, duration_s)


QUANTITIES = {"mean_power_w": 2, "theta_amplitude_rad": 3}  # the table's columns, with their decimals


def comparable(row_of: dict, start: float, key: str) -> bool:
    """A relative change is shown only against a value above 5 % of the run's largest, not against the
    near-zero power of the periods before the first wave arrives."""
    return abs(row_of[start][key][0]) > 0.05 * max(abs(r[key][0]) for r in row_of.values())


def run_names(runs: list[Path]) -> list[str]:
    """Folder names, with the parent folder where two runs share a name (e.g. a CPU and a GPU run)."""
    names = [run.name for run in runs]
    return [f"{run.parent.name}/{run.name}" if names.count(run.name) > 1 else run.name for run in runs]


def window_amplitude(run: Path, summary: dict, flap: int) -> float:
    """First-harmonic angle amplitude (rad) over the summary's power window, fitted beside a straight
    line (the drift-free value; summaries written before it have only the plain fit)."""
    if "theta_amplitude_detrended_rad" in summary:
        return summary["theta_amplitude_detrended_rad"][flap]
    period_s, _, ts = read_run(run, flap)
    return angle_amplitudes(ts["t_s"], ts["theta_rad"], summary["power_window_s"][0], period_s, trend=True)[0]


def spread_line(power_w: list[float], theta_rad: list[float]) -> str:
    """Mean and full range (max - min, in % of the mean) of the window power and amplitude of runs."""
    def band(values, unit, digits):
        m = float(np.mean(values))
        share = f"{100 * (max(values) - min(values)) / abs(m):.1f} % of the mean" if m else "mean is zero"
        return f"mean {m:.{digits}f} {unit}, range {min(values):.{digits}f}-{max(values):.{digits}f} ({share})"
    return (f"spread over {len(power_w)} finished runs: P_e {band(power_w, 'W/m', 2)}; "
            f"detrended theta {band(theta_rad, 'rad', 4)}")


def markdown(names: list[str], tables: list[list[dict]], last: int) -> str:
    """Power and amplitude columns for the latest ``last`` periods any run has, one row per run."""
    starts = sorted({round(r["window_s"][0], 6) for tab in tables for r in tab})[-last:]
    lookup = [{round(r["window_s"][0], 6): r for r in tab} for tab in tables]
    head = [f"P {s:.2f} s" for s in starts] + [f"theta {s:.2f} s" for s in starts]
    lines = ["| run | " + " | ".join(head) + " |", "|---|" + "---:|" * len(head)]

    def cells(row_of, fmt):
        return [fmt(row_of[s][key][0], digits) if s in row_of else "" for key, digits in QUANTITIES.items() for s in starts]

    for name, row_of in zip(names, lookup):
        lines.append(f"| {name} | " + " | ".join(cells(row_of, lambda v, n: f"{v:.{n}f}")) + " |")
    if len(tables) >= 2:
        a, b = lookup[-2], lookup[-1]
        both = {s: {k: [100 * (b[s][k][0] / a[s][k][0] - 1)] for k in QUANTITIES}
                for s in starts if s in a and s in b and all(comparable(a, s, k) for k in QUANTITIES)}
        lines.append(f"| {names[-1]} against {names[-2]} | "
                     + " | ".join(cells(both, lambda v, n: f"{v:+.1f} %")) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("runs", nargs="+", help="run folders (config.yaml and timeseries.csv)")
    ap.add_argument("--flap", type=int, default=0, help="flap index (default 0)")
    ap.add_argument("--last", type=int, default=5, help="how many of the latest periods to show (default 5)")
    ap.add_argument("--csv", help="also write every period of every run to this CSV file")
    a = ap.parse_args(argv)
    if a.flap < 0:
        ap.error(f"--flap must be >= 0, got {a.flap}")
    if a.last < 1:
        ap.error(f"--last must be >= 1, got {a.last}")
    runs = [Path(r) for r in a.runs]
    for run in runs:
        missing = [f for f in ("config.yaml", "timeseries.csv") if not (run / f).is_file()]
        if missing:
            ap.error(f"RUN {run} lacks {', '.join(missing)} (a waves run folder is needed)")
    try:
        tables = [run_periods(run, a.flap) for run in runs]
    except ValueError as exc:
        ap.error(str(exc))
    names = run_names(runs)
    print(markdown(names, tables, a.last))
    power_w, theta_rad = [], []
    for name, run in zip(names, runs):
        summary = run / "summary.json"
        if summary.is_file():
            s = json.loads(summary.read_text())
            if "theta_amplitude_rad" in s:
                detrended = window_amplitude(run, s, a.flap)
                print(f"{name}: window {s['power_window_s']} s, theta amplitude {s['theta_amplitude_rad'][a.flap]:.4f} rad, "
                      f"detrended {detrended:.4f} rad")
                if "mean_power_w" in s:
                    power_w.append(s["mean_power_w"][a.flap])
                    theta_rad.append(detrended)
    if len(power_w) >= 2:
        print(spread_line(power_w, theta_rad))
    if a.csv:
        output.write_csv(Path(a.csv), [{"run": n, "period_start_s": r["window_s"][0], "period_end_s": r["window_s"][1],
                                        "mean_power_w": r["mean_power_w"][0], "theta_amplitude_rad": r["theta_amplitude_rad"][0],
                                        "theta_mean_rad": r["theta_mean_rad"][0]}
                                       for n, tab in zip(names, tables) for r in tab])
    return 0


if __name__ == "__main__":
    sys.exit(main())
