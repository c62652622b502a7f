#!/usr/bin/env bash
# One device call: throughput of this tree against an older one on the same card, and the WC4 flap
# case (sealed, H/dp 15) with both, so a speed change is checked against its answer.
# Usage on the GPU machine: bash benchmarks/gpu_speed.sh OUTDIR OLD_TREE.tar [KEY=VALUE ...]
#   e.g. FLAP_VARIANTS=1 bash benchmarks/gpu_speed.sh OUT OLD.tar sph.density_gradient=in_force_pass
#   (a tree: `git archive COMMIT solver configs pyproject.toml`). Each KEY=VALUE names a variant of
#   this tree (`--set KEY=VALUE`) that is benchmarked (and run on the flap case with FLAP_VARIANTS=1).
#   bench: 10k (one small tank: steps/s), 250k, 1M, 4M particles, 300 timed steps; this tree also with
#   --profile at 1M (GPU time per kernel per step). NO_OLD_FLAP=1 skips the old tree's flap run.
set -uo pipefail
out=${1:?output folder}; old_tar=${2:?old tree tar}; shift 2
mkdir -p "$out/runs"
export PYTHONUNBUFFERED=1
here=$(pwd)
case_cfg=$here/benchmarks/results/gpu_flap_wc4_seal/sized_hdp15/config.yaml
nvidia-smi --query-gpu=name,driver_version,memory.total --format=csv,noheader | tee "$out/gpu.txt"
bench() { python3 -m solver.cli bench --device cuda --steps 300 "$@" 2>&1 >/dev/null | grep -v "^Module"; }
flap() { python3 -m solver.cli run "$case_cfg" --device cuda --no-progress --out "$1" "${@:2}" > "$1.log" 2>&1; \
         python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print(sys.argv[1], s['steps'], 'steps', round(s['wall_time_s'],1), 's', 'P_e', s['mean_power_w'], 'W/m', 'theta', s.get('theta_amplitude_rad'))" "$1/summary.json"; }
mkdir -p /tmp/old_tree && tar -xf "$old_tar" -C /tmp/old_tree
{
  echo "== this tree: bench";                  bench --sizes 10k,250k,1m,4m --out "$out/bench_new.json"
  for v in "$@"; do
    echo "== this tree, $v: bench";            bench --sizes 10k,250k,1m,4m --set "$v" --out "$out/bench_${v//[^a-z0-9]/_}.json"
  done
  echo "== this tree: profile 1M";             bench --sizes 1m --steps 50 --profile --out "$out/profile_new.json"
  ( cd /tmp/old_tree && echo "== old tree: bench" && bench --sizes 10k,250k,1m,4m --out "$out/bench_old.json" )
  echo "== this tree: sealed WC4 H/dp 15";     flap "$out/runs/new"
  if [ -n "${FLAP_VARIANTS:-}" ]; then
    for v in "$@"; do
      echo "== this tree, $v: sealed WC4 H/dp 15"; flap "$out/runs/${v//[^a-z0-9]/_}" --set "$v"
    done
  fi
  [ -z "${NO_OLD_FLAP:-}" ] && ( cd /tmp/old_tree && echo "== old tree: sealed WC4 H/dp 15" && flap "$out/runs/old" )
} 2>&1 | tee "$out/session.txt"
find "$out/runs" -name "particles_final.npz" -delete
find "$out/runs" -name "*.vtk" -delete
