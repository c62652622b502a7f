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
# Writes to $OUT: results.parquet, results.csv, sweep.json, calibration.tgz and sweep.log (the sweep's
# output, Warp's module loads summed into its last line: how many modules were compiled, in what time), and
# warp_kernels.tgz where a module was compiled (below). Copy
# the first four into STORE and commit them before the next call (one on a warm machine resumes from its own
# folder, below). The sweep runs on ${DEVICE:-cuda}. Exit codes are
# owsc sweep's: 3 cases are left for the next call, 0 none are, 1 none are and some diverged (their rows
# say how), 2 bad input (among it a BUDGET_S too short for every batch left, by the rate of the sweep's
# rows from the same card, STORE's or WORK's on a warm machine: the sweep then runs none and names the
# budget it needs), 143 stopped by the hard stop. --retry-diverged runs every diverged row again on every
# call that has it: give it to one call, not to all.
# On a machine still warm from an earlier call, the sweep resumes from that call's own folder (WORK,
# default /tmp/sweep_pieces) where it was made for the same STORE, GRID and options and holds every case
# STORE holds: a call made before the last one's files were copied into STORE repeats none of its cases.
# STORE's calibrations join the cache either way (those already there are kept).
# Warp's kernel cache is KERNELS (default /tmp/warp_kernels, outside WORK so that a new sweep keeps it):
# KERNELS_IN, a warp_kernels.tgz of an earlier call (another machine's), seeds it, and a call that had to
# compile a module returns the cache as $OUT/warp_kernels.tgz, so a fresh machine given it compiles nothing
# (a module whose source or Warp version differs is compiled as before). Keep it beside the checkout's
# machine files (e.g. .gpu/warp_kernels.tgz, not committed: it is built code) and carry it to the next machine.
# A hard stop 60 s after the budget (SIGTERM: the sweep stops at the end of its control interval; SIGKILL 30 s
# later) keeps the call inside its limit; a batch stopped that way resumes from its checkpoint in the next
# call on the same warm machine, and runs again from its start on a fresh one.
set -uo pipefail
store=${1:?STORE folder}; grid=${2:?GRID file}; budget=${3:?BUDGET_S}; shift 3
export PYTHONUNBUFFERED=1
work=${WORK:-/tmp/sweep_pieces}
export WARP_CACHE_PATH=${KERNELS:-/tmp/warp_kernels}
case $budget in ''|*[!0-9.]*|*.*.*) echo "BUDGET_S must be a number of seconds, got '$budget'" >&2; exit 2;; esac
origin=$(printf '%s\n' "$store" "$grid" "$@")
# The cases of a sweep folder's results.csv, one a line, sorted (none where it has no table).
cases() { if [ -f "$1/results.csv" ]; then python3 -c "import csv, sys; print(*sorted(r['case'] for r in csv.DictReader(open(sys.argv[1]))), sep='\n')" "$1/results.csv"; fi; }
in_store=$(cases "$store"); in_work=$(cases "$work/sweep")
if [ -f "$work/origin" ] && [ "$(cat "$work/origin")" = "$origin" ] && [ -z "$(LC_ALL=C comm -23 <(echo "$in_store") <(echo "$in_work"))" ]; then
  echo "resuming from $work/sweep, the last call's folder on this machine ($(grep -c . <<< "$in_work") cases; $store: $(grep -c . <<< "$in_store"))"
else
  rm -rf "$work" && mkdir -p "$work/sweep" "$work/cache"
  for f in results.parquet results.csv sweep.json; do
    if [ -f "$store/$f" ]; then cp "$store/$f" "$work/sweep/"; fi
  done
  printf '%s\n' "$origin" > "$work/origin"
fi
mkdir -p "$OUT"
if [ -f "$store/calibration.tgz" ]; then tar xzf "$store/calibration.tgz" -C "$work/cache" --skip-old-files; fi
mkdir -p "$WARP_CACHE_PATH"
if [ -n "${KERNELS_IN:-}" ]; then  # a cache that fails to unpack costs only the compilation it would have saved
  if [ -f "$KERNELS_IN" ] && tar xzf "$KERNELS_IN" -C "$WARP_CACHE_PATH" --skip-old-files; then
    echo "Warp's kernel cache seeded from $KERNELS_IN"
  else
    echo "warning: KERNELS_IN $KERNELS_IN could not be unpacked; Warp compiles what its cache lacks" >&2
  fi
fi
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>/dev/null || true
hard=$(python3 -c "import math; print(math.ceil(float('$budget') + 60))")
OWSC_WARP_LOG=info timeout --preserve-status -k 30 -s TERM "$hard" python3 -m agents.cli sweep "$grid" --device "${DEVICE:-cuda}" --no-progress \
  --out "$work/sweep" --cache-dir "$work/cache" --time-budget-s "$budget" "$@" 2>&1 | tee "$work/call.log" \
  | grep -v "^Module\|^Warp [0-9.]* initialized\|^   CUDA Toolkit\|^   Devices:\|^     \"\|^   Kernel cache:\|^     /" > "$OUT/sweep.log"
rc=${PIPESTATUS[0]}
# Warp's line a module load (and its start-up banner) becomes one summary line: what compiling the kernels
# cost this call (a fresh machine compiles them; a warm one loads them from Warp's kernel cache)
modules=$({ grep "^Module" "$work/call.log" || true; } | awk -v rc="$rc" '
  match($0, /took [0-9.]+ ms/) { ms = substr($0, RSTART + 5, RLENGTH - 8) + 0
    if ($0 ~ /\(compiled\)/) { nc++; tc += ms } else if ($0 ~ /\(error\)/) { ne++ } else { nk++; tk += ms } }
  END { printf "Warp modules: %d compiled in %.1f s, %d loaded from the kernel cache in %.1f s%s%s\n", nc, tc / 1000,
               nk, tk / 1000, ne ? sprintf(", %d failed to load", ne) : "",
               (rc == 143 || rc == 137) ? " (stopped by the hard stop: a module then loading is not counted)" : "" }')
echo "$modules" >> "$OUT/sweep.log"
tail -20 "$OUT/sweep.log"
for f in results.parquet results.csv sweep.json; do
  if [ -f "$work/sweep/$f" ]; then cp "$work/sweep/$f" "$OUT/"; fi
done
if [ -d "$work/cache/calibration" ]; then tar czf "$OUT/calibration.tgz" -C "$work/cache" calibration; fi
case $modules in "Warp modules: 0 compiled"*) ;; *) tar czf "$OUT/warp_kernels.tgz" -C "$WARP_CACHE_PATH" . ;; esac  # the cache gained a module
echo "owsc sweep exit $rc"
exit "$rc"
