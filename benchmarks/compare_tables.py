"""Two sweep tables case by case: the same cases run with two schemes, or on two cards.

    python benchmarks/compare_tables.py BASE.parquet OTHER.parquet [--only PATTERN ...]   (or .csv)

For every case in both tables (or those matching a pattern): total power of each and OTHER's error
against BASE in %, the clean window's power likewise (where both tables have it; older tables do not),
the angle amplitude's error, excluded particles, divergence, and the GPU seconds a tank with their ratio.
Ends with the largest power error, the mean time ratio and whether every row's powers are bit for bit the
same (the angle amplitude is fitted on the host and may differ in its last digit between machines). Prints
a Markdown table.
"""

from __future__ import annotations

import argparse
import fnmatch
import sys
from pathlib import Path

from agents.plot_sweep import read_table


def pct(a, b):
    return None if a is None or b is None else 100.0 * (b / a - 1.0)


def fmt(x, spec):
    return "-" if x is None else format(x, spec)


def compare(base: list[dict], other: list[dict]) -> tuple[list[str], dict]:
    by_case = {r["case"]: r for r in base}
    lines = ["| case | P base (W/m) | P other | error | P clean, error | angle error | excluded | s a tank, ratio |",
             "|---|---:|---:|---:|---:|---:|---:|---:|"]
    errors, ratios, identical = [], [], True
    for o in other:
        b = by_case.get(o["case"])
        if b is None:
            continue
        if o["diverged"] or b["diverged"]:
            identical = False
            lines.append(f"| {o['case']} | {'diverged' if b['diverged'] else fmt(b['power_total_w'], '.3f')} | "
                         f"{(o.get('divergence') or 'diverged') if o['diverged'] else fmt(o['power_total_w'], '.3f')} "
                         "| | | | | |")
            continue
        err = pct(b["power_total_w"], o["power_total_w"])
        errors.append(err)
        ratio = o["wall_time_per_tank_s"] / b["wall_time_per_tank_s"]
        ratios.append(ratio)
        identical &= all(b[k] == o[k] for k in ("power_total_w", "power_0_w", "power_1_w"))
        lines.append(f"| {o['case']} | {b['power_total_w']:.3f} | {o['power_total_w']:.3f} | {err:+.2f} % | "
                     f"{fmt(pct(b['power_clean_total_w'], o['power_clean_total_w']), '+.2f')} % | "
                     f"{fmt(pct(b['angle_amplitude_0_rad'], o['angle_amplitude_0_rad']), '+.2f')} % | "
                     f"{b['excluded_particles'] or 0} / {o['excluded_particles'] or 0} | "
                     f"{b['wall_time_per_tank_s']:.1f} / {o['wall_time_per_tank_s']:.1f}, {ratio:.3f} |")
    summary = {"cases": len(lines) - 2, "max_abs_error_pct": max(map(abs, errors), default=None),
               "mean_time_ratio": sum(ratios) / len(ratios) if ratios else None, "identical": identical and bool(errors)}
    return lines, summary


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("base")
    ap.add_argument("other")
    ap.add_argument("--only", action="append", default=[], metavar="PATTERN", help="cases matching (fnmatch)")
    a = ap.parse_args(argv)
    try:
        rows = [read_table(Path(p)) for p in (a.base, a.other)]  # older tables' missing columns come as None
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    if a.only:  # matched as owsc sweep --only matches
        rows = [[r for r in t if any(fnmatch.fnmatchcase(r["case"], p) for p in a.only)] for t in rows]
    lines, s = compare(*rows)
    if s["cases"] == 0:
        print("no case is in both tables", file=sys.stderr)
        return 2
    print("\n".join(lines))
    print(f"\n{s['cases']} cases; largest |power error| {fmt(s['max_abs_error_pct'], '.2f')} %; "
          f"GPU time a tank, other / base: {fmt(s['mean_time_ratio'], '.3f')}; bit for bit the same: {s['identical']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
