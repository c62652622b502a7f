#!/usr/bin/env bash
# One device call: one tank layout of the paper's grid (its six dampings, one batch of tanks) through
# `owsc sweep` on the GPU, for the cases per GPU-hour a sweep gives.
# Usage on the GPU machine: bash benchmarks/gpu_sweep_layout.sh OUTDIR [PATTERN] [--set KEY=VALUE ...]
#   PATTERN default 'single_wc-4_shape-rectangular_*'
set -uo pipefail
o=${1:?output folder}; pattern=${2:-'single_wc-4_shape-rectangular_*'}; shift 2 2>/dev/null || shift $#
export PYTHONUNBUFFERED=1
mkdir -p $o
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
start=$(date +%s.%N)
python3 -m agents.cli sweep configs/paper/grid.yaml --only "$pattern" --device cuda --no-progress \
  --out $o/sweep --cache-dir $o/cache "$@" 2>&1 | grep -v "^Module" | tail -30
rc=${PIPESTATUS[0]}
echo "wall of the whole command: $(python3 -c "import time; print(round(time.time() - $start, 1))") s"
ls $o/sweep
exit $rc  # owsc sweep's: 0 done, 1 a case diverged
