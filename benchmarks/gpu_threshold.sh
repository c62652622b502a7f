#!/usr/bin/env bash
# One device call, about 5 minutes of an H200: shifting's free-surface threshold 1.9 (sph.shifting.
# free_surface_threshold, default 1.5) on the sealed WC4 single-flap case at H/dp 10, 15 and 20 against the
# default, and on the empty WC4 flume at H/dp 15 (the incident wave's height and its loss per wavelength).
# Usage on the GPU machine: bash benchmarks/gpu_threshold.sh OUTDIR
set -uo pipefail
o=${1:?output folder}; mkdir -p $o
fs=sph.shifting.free_surface_threshold=1.9
timeout 80 bash benchmarks/gpu_flap_variants.sh $o/flap10 10 "fs19:$fs base:" 40
timeout 70 bash benchmarks/gpu_flap_variants.sh $o/flap15 15 "fs19:$fs" 10
timeout 150 bash benchmarks/gpu_waves.sh $o/w "4:15:$fs 4:15" 70
timeout 150 bash benchmarks/gpu_flap_variants.sh $o/flap20 20 "fs19:$fs" 10
