#!/usr/bin/env bash
# One device call: paper wave conditions without structure (optionally the throughput benchmark first).
# Usage on the GPU machine:
#   bash benchmarks/gpu_waves.sh OUTDIR "4:15 4:15:waves.order=1,sph.alpha_visc=0.005 1:15" [BUDGET_S] [bench]
# Each case is WC:H/dp[:overrides]; a case is not started once BUDGET_S (default 540) seconds have passed.
set -uo pipefail
out=${1:?output folder}; cases=${2:-"1:15 2:15 3:15 4:15 5:15 6:15"}; budget=${3:-540}; bench=${4:-}
mkdir -p "$out/runs"
export PYTHONUNBUFFERED=1
start=$(date +%s)
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$out/gpu.txt"
if [ -n "$bench" ]; then
  python3 -m solver.cli bench --device cuda --sizes 1m,4m --steps 300 --profile --out "$out/bench_symplectic.json" 2>&1 >/dev/null | grep -v "^Module" | tee "$out/bench.txt"
fi
for c in $cases; do
  if [ $(( $(date +%s) - start )) -gt "$budget" ]; then echo "budget reached, skipping $c" | tee -a "$out/waves.txt"; continue; fi
  IFS=: read -r n hdp extra <<< "$c"
  sets=(--set waves.height_over_dp=$hdp)
  tag="wc${n}_hdp$hdp"
  if [ -n "$extra" ]; then
    IFS=, read -ra kv <<< "$extra"
    for s in "${kv[@]}"; do sets+=(--set "$s"); done
    tag="${tag}_$(echo "$extra" | tr ',=' '_-')"
  fi
  python3 -m solver.cli run configs/paper/wc$n.yaml --device cuda --no-progress "${sets[@]}" \
    --out "$out/runs/$tag" > "$out/runs/$tag.log" 2>&1
  python3 benchmarks/print_wave_summary.py "$out/runs/$tag/summary.json" | tee -a "$out/waves.txt"
  rm -f "$out/runs/$tag/particles_final.npz" "$out/runs/$tag/checkpoint.npz"
done
tar czf "$out/runs.tgz" -C "$out" runs && rm -rf "$out/runs"
