#!/usr/bin/env bash
# One device call of the speed-accuracy series (benchmarks/speed_accuracy.py), resumable across calls
# on a warm machine: runs live in scratch/ (git-ignored, kept between calls); the finished summaries,
# results.csv and the chart come back in OUT/series.tgz.
# Usage: bash benchmarks/gpu_speed_accuracy.sh OUT SERIES_NAME -- <speed_accuracy.py arguments without --out>
# STOP_AFTER_S=N stops the series after N seconds (the running case keeps its last checkpoint) so that
# the results still come back inside the device call's limit.
set -uo pipefail
out=${1:?output folder}; name=${2:?series name}; shift 2; [ "${1:-}" = "--" ] && shift
export PYTHONUNBUFFERED=1
mkdir -p "$out" scratch
timeout "${STOP_AFTER_S:-0}" python3 benchmarks/speed_accuracy.py --device cuda --out "scratch/$name" "$@" 2>&1 | grep -v "^Module" | tee "$out/series.txt"
# Chart and table from whatever has finished (also after a stop).
python3 benchmarks/speed_accuracy.py --out "scratch/$name" "$@" --plot-only 2>&1 | grep -v "^Module" | tail -12 >> "$out/series.txt"
tar czf "$out/series.tgz" --exclude='*.npz' --exclude='*.vtk' -C scratch "$name"
