"""Are two run folders the same run? Compares timeseries.csv byte for byte and summary.json apart from timings.

    python benchmarks/compare_runs.py RUN_A RUN_B

Prints "identical" or where they first differ (row, column, both values) and exits 0 / 1.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

# Keys of summary.json that measure the machine, not the run.
TIMING_KEYS = {"wall_time_s", "compile_time_s", "setup_time_s", "particle_steps_per_s"}


def first_difference(a: Path, b: Path) -> str | None:
    rows_a = (a / "timeseries.csv").read_text().splitlines()
    rows_b = (b / "timeseries.csv").read_text().splitlines()
    header = rows_a[0].split(",")
    for i, (ra, rb) in enumerate(zip(rows_a, rows_b)):
        if ra != rb:
            for name, va, vb in zip(header, ra.split(","), rb.split(",")):
                if va != vb:
                    return f"timeseries.csv row {i}, column {name}: {va} against {vb}"
    if len(rows_a) != len(rows_b):
        return f"timeseries.csv has {len(rows_a)} rows against {len(rows_b)}"
    sa, sb = (json.loads((d / "summary.json").read_text()) for d in (a, b))
    for key in sorted(set(sa) | set(sb)):
        if key not in TIMING_KEYS and sa.get(key) != sb.get(key):
            return f"summary.json {key}: {sa.get(key)!r} against {sb.get(key)!r}"
    return None


def main(argv: list[str]) -> int:
    a, b = (Path(x) for x in argv)
    diff = first_difference(a, b)
    print(f"{a} vs {b}: {diff or 'identical'}")
    return 0 if diff is None else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
