#!/usr/bin/env bash
# One device call, about 9 minutes of an H100: shifting's free-surface threshold 1.9 (sph.shifting.
# free_surface_threshold, default 1.5), alone and with the wider kernel (sph.coef_h = 1.6, default 1.3)
# and no artificial viscosity (sph.alpha_visc = 0), on the sealed WC4 single-flap case at H/dp 10, 15 and
# 20 (the default at H/dp 10 in the same call), then the empty WC4 flume at H/dp 15 with and without the
# threshold if time is left (the call's limit cuts it). Each variant is skipped once its budget is spent.
# Usage on the GPU machine: bash benchmarks/gpu_threshold.sh OUTDIR
set -uo pipefail
o=${1:?output folder}; mkdir -p $o
fs=sph.shifting.free_surface_threshold=1.9
h16=sph.coef_h=1.6
a0=sph.alpha_visc=0
timeout 150 bash benchmarks/gpu_flap_variants.sh $o/flap10 10 "fs19:$fs fs19h16:$fs,$h16 base: fs19a0h16:$fs,$h16,$a0" 100
timeout 150 bash benchmarks/gpu_flap_variants.sh $o/flap15 15 "fs19h16:$fs,$h16 fs19:$fs" 60
timeout 250 bash benchmarks/gpu_flap_variants.sh $o/flap20 20 "fs19h16:$fs,$h16 fs19:$fs" 110
timeout 150 bash benchmarks/gpu_waves.sh $o/w "4:15:$fs,$h16 4:15" 70
