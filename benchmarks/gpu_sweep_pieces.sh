#!/usr/bin/env bash
# One device call of a sweep too long for one: whole batches of GRID that fit BUDGET_S seconds
# (owsc sweep --time-budget-s), resumed from a folder of this checkout and returned to $OUT, so that a
# sweep of GPU-hours goes in calls of at most 10 minutes on machines that do not outlive a call.
#
# Usage on the GPU machine: bash benchmarks/gpu_sweep_pieces.sh STORE GRID BUDGET_S [owsc sweep options ...]
#   STORE   the sweep's folder in this checkout (e.g. benchmarks/results/grid_hdp15): results.parquet,
#           results.csv, sweep.json and calibration.tgz (the calibration cache) of the calls before it;
#           absent or empty for the first call.
#   GRID    e.g. configs/paper/grid.yaml; the options go to owsc sweep (e.g. --calibrate --only 'single_*';
#           give the same ones every call: they are part of the sweep).
# Writes to $OUT: results.parquet, results.csv, sweep.json, calibration.tgz and sweep.log. Copy the first
# four into STORE and commit them before the next call. The sweep runs on ${DEVICE:-cuda}; exit 3 from owsc sweep means cases are left for the next call, 0 that none are.
# A hard stop 60 s after the budget (SIGTERM: the sweep stops at the end of its control interval) keeps the
# call inside its limit; a batch stopped that way is lost with the machine and runs again next time.
set -uo pipefail
store=${1:?STORE folder}; grid=${2:?GRID file}; budget=${3:?BUDGET_S}; shift 3
export PYTHONUNBUFFERED=1
work=/tmp/sweep_pieces
rm -rf "$work" && mkdir -p "$work/sweep" "$work/cache" "$OUT"
for f in results.parquet results.csv sweep.json; do
  if [ -f "$store/$f" ]; then cp "$store/$f" "$work/sweep/"; fi
done
if [ -f "$store/calibration.tgz" ]; then tar xzf "$store/calibration.tgz" -C "$work/cache"; fi
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null || true
hard=$(python3 -c "import math; print(math.ceil($budget + 60))")
timeout -s TERM "$hard" python3 -m agents.cli sweep "$grid" --device "${DEVICE:-cuda}" --no-progress \
  --out "$work/sweep" --cache-dir "$work/cache" --time-budget-s "$budget" "$@" 2>&1 | grep -v "^Module" > "$OUT/sweep.log"
rc=${PIPESTATUS[0]}
tail -20 "$OUT/sweep.log"
for f in results.parquet results.csv sweep.json; do
  if [ -f "$work/sweep/$f" ]; then cp "$work/sweep/$f" "$OUT/"; fi
done
if [ -d "$work/cache/calibration" ]; then tar czf "$OUT/calibration.tgz" -C "$work/cache" calibration; fi
echo "owsc sweep exit $rc"
exit "$rc"
