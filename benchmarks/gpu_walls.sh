#!/usr/bin/env bash
# One device call: the speed of this tree against e926f48 (the code before sessions 18-19 changed the step)
# with and without sph.density_gradient = in_force_pass, the sealed WC4 H/dp 15 flap case and the WC4 flume
# (H/dp 15) with sph.boundary_density = extrapolated (the flume also without), and the standing wave at
# d/dp 100 with the free-surface threshold 1.9 (and the flap with it). About 6 minutes of an H200.
# Usage on the GPU machine: bash benchmarks/gpu_walls.sh OUTDIR OLD_TREE.tar
#   (OLD_TREE.tar: `git archive e926f48 solver configs pyproject.toml`)
set -uo pipefail
o=${1:?output folder}; old_tar=${2:?old tree tar}
export PYTHONUNBUFFERED=1
mkdir -p $o /tmp/old && tar -xf "$old_tar" -C /tmp/old
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
b() { python3 -m solver.cli bench --device cuda --steps 300 --sizes 10k,250k,1m,4m "$@" 2>&1 >/dev/null | grep -v "^Module"; }
echo "== this tree: bench"; b --out $o/bench_new.json
echo "== this tree, in_force_pass: bench"; b --set sph.density_gradient=in_force_pass --out $o/bench_ifp.json
( cd /tmp/old && echo "== e926f48: bench" && b --out $o/bench_old.json )
echo "== flap, sealed WC4 H/dp 15: extrapolated walls, and with shifting's free-surface threshold 1.9"
timeout 180 bash benchmarks/gpu_flap_variants.sh $o/flap15 15 \
  "ex:sph.boundary_density=extrapolated ex_fs19:sph.boundary_density=extrapolated,sph.shifting.free_surface_threshold=1.9" 90
echo "== flume WC4 H/dp 15"
timeout 130 bash benchmarks/gpu_waves.sh $o/w "4:15:sph.boundary_density=extrapolated 4:15" 60
echo "== standing wave d/dp 100, a 16 mm: free-surface threshold 1.9"
timeout 60 bash benchmarks/gpu_standing_wave.sh $o "0.0025:0.016:shifting-fs-1.9,boundary-extrapolated-fs-1.9" 50
