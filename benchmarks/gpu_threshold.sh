#!/usr/bin/env bash
# One device call, about 10 minutes of an H100 (the call's limit cuts what does not fit): shifting's
# free-surface threshold 1.9 (sph.shifting.free_surface_threshold, default 1.5) on the sealed WC4 single-flap
# case. First gpu_threshold_short.sh (the threshold at H/dp 20, 15 and 10, with the wider kernel
# sph.coef_h = 1.6 at 20, the default at 10), then the wider kernel at H/dp 15 and 10, with no artificial
# viscosity (sph.alpha_visc = 0) at 10, then the empty WC4 flume at H/dp 15 with and without them.
# Each part is cut by its own timeout, and a variant is skipped once its budget is spent.
# Usage on the GPU machine: bash benchmarks/gpu_threshold.sh OUTDIR
set -uo pipefail
o=${1:?output folder}; mkdir -p $o
fs=sph.shifting.free_surface_threshold=1.9
h16=sph.coef_h=1.6
a0=sph.alpha_visc=0
bash benchmarks/gpu_threshold_short.sh $o
timeout 80 bash benchmarks/gpu_flap_variants.sh $o/flap15 15 "fs19h16:$fs,$h16" 10
timeout 90 bash benchmarks/gpu_flap_variants.sh $o/flap10 10 "fs19h16:$fs,$h16 fs19a0h16:$fs,$h16,$a0" 50
timeout 150 bash benchmarks/gpu_waves.sh $o/w "4:15:$fs,$h16 4:15" 70
