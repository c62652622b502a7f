"""Markdown table of wave calibrations, before (the paddle as designed, scale 1) and after (the factor kept).

    python benchmarks/calibration_table.py OUTDIR/wc*.json

Each file is the JSON `owsc calibrate` prints (benchmarks/calibrate_conditions.sh keeps one per condition);
the dp and device come from the cache entry beside it (OUTDIR/cache/calibration/KEY.json) when present.
"""

import json
import sys
from pathlib import Path


def main(argv: list[str]) -> int:
    print("| condition | dp (m) | target H (m) | before: H at the structure (m) | before: error "
          "| runs: scale -> error | factor | after: H (m) | after: error | within tolerance | wall (s, all runs) |")
    print("|---|---:|---:|---:|---:|---|---:|---:|---:|---|---:|")
    for name in argv:
        path = Path(name)
        result = json.loads(path.read_text())
        runs = result["iterations"]
        entry = path.parent / "cache" / "calibration" / f"{result['key']}.json"
        stored = json.loads(entry.read_text()) if entry.is_file() else {}
        dp = stored.get("empty_tank", {}).get("sph", {}).get("dp")
        first = runs[0]
        before = (f"{first['measured_height_m']:.4f} | {100 * first['error']:+.2f} %" if first["scale"] == 1.0
                  else "- | -")  # a calibration resumed from another start has no scale-1 run
        steps = ", ".join(f"{r['scale']:.3f} -> {100 * r['error']:+.2f} %" for r in runs)
        after = result["measured_height_m"] / result["target_height_m"] - 1
        dp_text = f"{dp:.4f}" if dp is not None else "-"
        print(f"| {path.stem} | {dp_text} | {result['target_height_m']:g} | {before} | {steps} | {result['factor']:.4f} "
              f"| {result['measured_height_m']:.4f} | {100 * after:+.2f} % | {'yes' if result['converged'] else 'no'} "
              f"| {sum(r['wall_time_s'] for r in runs):.0f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
