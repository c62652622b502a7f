#!/usr/bin/env bash
# Device calls of a learned-controller study on one GPU, one stage per call (each under 10 minutes):
#   bash benchmarks/gpu_rl.sh train   OUTDIR [TIMESTEPS]   SAC on WC4 (one flap, dp 0.03 m, 64 tanks); stops
#                                                          cleanly (SIGTERM, exit 143) before the call's limit
#   bash benchmarks/gpu_rl.sh resume  OUTDIR               continues that run (same limit)
#   bash benchmarks/gpu_rl.sh both    OUTDIR [TIMESTEPS]   train, then compare, in one call
#   bash benchmarks/gpu_rl.sh compare OUTDIR               the model against the best constant damping, the
#                                                          linear-theory optimum and the best switched controller
# Runs live in runs/ on the GPU machine (kept while it stays warm); the small files go to OUTDIR.
set -uo pipefail
stage=${1:?stage}; out=${2:?output folder}; steps=${3:-40000}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
W4="configs/paper/wc4.yaml --set flaps.count=1 --set waves.height_over_dp=4.9"
C="--device cuda --cache-dir runs/cache"
run=runs/train/wc4_sac
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$out/gpu.txt"
case $stage in
  train)   timeout -s TERM ${TRAIN_LIMIT_S:-480} python3 -m agents.cli train $W4 $C --algo sac --num-envs 64 --timesteps "$steps" \
             --seed 0 --out $run 2>&1 | tr '\r' '\n' | grep -v "^Module" | tail -25 ;;
  resume)  timeout -s TERM 480 python3 -m agents.cli train --resume $run --device cuda 2>&1 | tr '\r' '\n' | tail -25 ;;
  both)    bash "$0" train "$out" "$steps"; bash "$0" compare "$out"; exit 0 ;;
  compare) python3 -m agents.cli compare configs/paper/wc4.yaml $C --policy $run --policy best-constant \
             --policy linear-optimum --policy best-switched --out runs/compare/wc4_sac 2>&1 | grep -v "^Module" | tail -30
           cp runs/compare/wc4_sac/summary.json "$out/compare_summary.json"
           cp runs/compare/wc4_sac/*.png "$out/" ;;
esac
cp $run/config.yaml $run/summary.json "$out/" 2>/dev/null
cp $run/progress*.csv "$out/" 2>/dev/null
exit 0
