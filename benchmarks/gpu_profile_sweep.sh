#!/usr/bin/env bash
# Where a grid batch's GPU time goes, in one device call (about 4 minutes on an H100 with a cold kernel cache).
# The WC4 single-flap batch of six steps 3.4e8 particle-steps/s through owsc sweep (6 x 81,081 particles,
# RESULTS.md, "The WC4 single-flap sweep at H/dp 15"), the dam-break bench about 6e8 at 1M: this says which
# kernels, or which waits between them, make the difference, and what batches of 24 tanks (the four shapes
# of a condition, if they shared a batch) would gain over six.
#   1. benchmarks/bench_env.py on configs/paper/wc4.yaml's single flap at H/dp 15 (0.1 s control steps from a
#      0.5 s warm start): 1, 6 and 24 tanks, each timed graphed and then profiled per kernel (--profile).
#   2. owsc bench --profile on the dam break at 500k particles (about the batch of six): the same scheme
#      without flaps, paddle, damping zone or walls of a flume.
# Usage on the GPU machine: bash benchmarks/gpu_profile_sweep.sh   (writes $OUT/bench_env_wc4.json,
# $OUT/bench_500k.json and $OUT/log.txt)
set -uo pipefail
export PYTHONUNBUFFERED=1
mkdir -p "$OUT"
exec > >(tee "$OUT/log.txt") 2>&1
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
status=0
keep() { local rc=${PIPESTATUS[0]}; if [ "$rc" -ne 0 ] && [ "$status" -eq 0 ]; then status=$rc; fi; }
python3 benchmarks/bench_env.py --config configs/paper/wc4.yaml --set flaps.count=1 --device cuda --num-envs 1,6,24 \
  --control-interval-s 0.1 --steps 3 --warmup-s 0.5 --warm-phases 1 --profile --out "$OUT/bench_env_wc4.json" 2>&1 \
  | grep -v "^Module"; keep
python3 -m solver.cli bench --device cuda --sizes 500k --steps 300 --profile --out "$OUT/bench_500k.json" 2>&1 \
  | grep -v "^Module"; keep
echo "exit $status"
exit "$status"
