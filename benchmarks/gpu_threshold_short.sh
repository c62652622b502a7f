#!/usr/bin/env bash
# One device call, about 7 minutes of an H100: the short form of gpu_threshold.sh for a call with little
# budget left. The sealed WC4 single flap with shifting's free-surface threshold 1.9 (sph.shifting.
# free_surface_threshold, default 1.5) at H/dp 20 (alone, then with sph.coef_h = 1.6), 15 and 10, and the
# default at H/dp 10 in the same call (the CPU pair at H/dp 10 is in RESULTS.md, "The flap at H/dp 10 with
# shifting's threshold 1.9"). Each part is cut by its own timeout.
# Usage on the GPU machine: bash benchmarks/gpu_threshold_short.sh OUTDIR
set -uo pipefail
o=${1:?output folder}; mkdir -p $o
fs=sph.shifting.free_surface_threshold=1.9
h16=sph.coef_h=1.6
timeout 300 bash benchmarks/gpu_flap_variants.sh $o/flap20 20 "fs19:$fs fs19h16:$fs,$h16" 140
timeout 100 bash benchmarks/gpu_flap_variants.sh $o/flap15 15 "fs19:$fs" 60
timeout 120 bash benchmarks/gpu_flap_variants.sh $o/flap10 10 "fs19:$fs base:" 60
