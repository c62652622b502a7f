#!/usr/bin/env bash
# One device call: is a GPU run repeatable bit for bit, and what did per-tank clocks and the ordered
# torque sum cost? Runs `owsc bench` (250k / 1M / 4M) and the sealed WC4 H/dp 15 flap case twice
# with this tree, and both once with an older tree for comparison on the same card.
# Usage on the GPU machine: [SKIP_BENCH=1] bash benchmarks/gpu_determinism.sh OUTDIR [OLD_TREE.tar]
#   (OLD_TREE.tar: `git archive COMMIT solver configs pyproject.toml`)
set -uo pipefail
out=${1:?output folder}
old_tar=${2:-}
mkdir -p "$out/runs"
export PYTHONUNBUFFERED=1
here=$(pwd)
case_cfg=benchmarks/results/gpu_flap_wc4_seal/sized_hdp15/config.yaml
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
bench() { [ -n "${SKIP_BENCH:-}" ] && return; python3 -m solver.cli bench --device cuda --steps 300 --sizes 250k,1m,4m "$@" 2>&1 >/dev/null | grep -v "^Module"; }
flap() { python3 -m solver.cli run "$here/$case_cfg" --device cuda --no-progress --out "$1" > "$1.log" 2>&1; \
         python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(sys.argv[1], s['steps'], 'steps', round(s['wall_time_s'],1), 's', 'P_e', s['mean_power_w'], 'W/m')" "$1/summary.json"; }
{
  echo "== this tree: bench"; bench --out "$out/bench_new.json"
  echo "== this tree: sealed WC4 H/dp 15, twice"
  flap "$out/runs/new_a"; flap "$out/runs/new_b"
  python3 benchmarks/compare_runs.py "$out/runs/new_a" "$out/runs/new_b"
  if [ -n "$old_tar" ]; then
    mkdir -p /tmp/old_tree && tar -xf "$old_tar" -C /tmp/old_tree
    cd /tmp/old_tree
    echo "== old tree: bench"; bench --out "$out/bench_old.json"
    echo "== old tree: sealed WC4 H/dp 15"
    flap "$out/runs/old_a"
    cd "$here"
    python3 benchmarks/compare_runs.py "$out/runs/new_a" "$out/runs/old_a"
  fi
} 2>&1 | tee "$out/session.txt"
# Keep what travels back small: the run folders' time series and summaries only.
find "$out/runs" -name "particles_final.npz" -delete
