#!/usr/bin/env bash
# The wave calibration (issue 20, item 1) of the paper's conditions, one after the other: for each
# configs/paper/wcN.yaml, `owsc calibrate` runs the empty sized tank and scales the paddle until the
# height at the structure is within 2 % of the target (at most 3 runs). Its JSON (every run: scale,
# measured height, error, wall time) goes to OUTDIR/wcN.json, the cache to OUTDIR/cache, so a stopped
# study continues where it was (finished conditions come from the cache, finished runs from the runs file).
# Tabulate with: python benchmarks/calibration_table.py OUTDIR/wc*.json
# Usage: bash benchmarks/calibrate_conditions.sh OUTDIR "1 2 3 4 5 6" --device cpu --set waves.height_over_dp=5 ...
set -uo pipefail
o=${1:?output folder}; conditions=${2:?conditions, e.g. "4 1 2"}; shift 2
mkdir -p "$o"
for n in $conditions; do
  owsc calibrate configs/paper/wc$n.yaml --cache-dir "$o/cache" "$@" > "$o/wc$n.json.part" 2> "$o/wc$n.log"
  rc=$?
  # rc 1 with a JSON is a calibration that did not reach the tolerance: kept (it is a result)
  if [ -s "$o/wc$n.json.part" ]; then mv "$o/wc$n.json.part" "$o/wc$n.json"; else rm -f "$o/wc$n.json.part"; fi
  echo "wc$n: rc $rc"
done
