#!/usr/bin/env bash
# One device call: the closed-tank standing wave (configs/validation/standing_wave.yaml) at finer
# resolutions than the CPU tests, over some of the knob map's variants (solver.studies.knob_map).
# Usage on the GPU machine: bash benchmarks/gpu_standing_wave.sh OUTDIR "DP:AMPLITUDE[:VARIANT,...] ..." [BUDGET_S]
#   e.g. "0.0025:0.005 0.0025:0.016:baseline,shifting-off 0.00125:0.016"; each entry is one knob-map folder
#   OUTDIR/sw_dp<DP>_a<A>/ (resumable); no new entry is started once BUDGET_S (default 500) seconds have passed.
set -uo pipefail
out=${1:?output folder}; entries=${2:?entries}; budget=${3:-500}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
start=$(date +%s)
nvidia-smi --query-gpu=name --format=csv,noheader | tee "$out/gpu_sw.txt"
for e in $entries; do
  left=$(( budget - ($(date +%s) - start) ))
  if [ "$left" -le 0 ]; then echo "budget reached, skipping $e" | tee -a "$out/standing_wave.txt"; continue; fi
  IFS=: read -r dp amp variants <<< "$e"
  only=(); [ -n "$variants" ] && only=(--only ${variants//,/ })
  echo "== dp $dp, amplitude $amp m" | tee -a "$out/standing_wave.txt"
  python3 benchmarks/knob_map.py --case standing-wave --dp "$dp" --set "standing_wave.amplitude_m=$amp" \
    --device cuda --max-wall-s "$left" --out "$out/sw_dp${dp}_a${amp}" "${only[@]}" 2>&1 | grep -v "^Module" | tee -a "$out/standing_wave.txt"
  find "$out/sw_dp${dp}_a${amp}" \( -name "particles_final.npz" -o -name "checkpoint.npz" -o -name "*.vtk" \) -delete
done
