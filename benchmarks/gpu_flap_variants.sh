#!/usr/bin/env bash
# One device call: the sealed sized WC4 single-flap case at one resolution with several settings, one
# after the other (e.g. to check an option against the default at the converged resolution).
# Usage on the GPU machine:
#   bash benchmarks/gpu_flap_variants.sh OUTDIR HDP "base: ifp:sph.density_gradient=in_force_pass ..." [BUDGET_S]
# HDP is 10, 15, 20, 28.5 or 36.75 (benchmarks/results/gpu_flap_wc4_seal/sized_hdpHDP/config.yaml);
# each variant is TAG:KEY=VALUE[,KEY=VALUE...]; one is not started once BUDGET_S (default 400) have passed.
# The run folders (OUTDIR/runs/TAG, without their particle snapshots) are also packed into OUTDIR/runs.tgz
# without their timeseries (which go into OUTDIR/timeseries.tgz) and VTK snapshots (40 MB for eight runs): a device call returns files at most two
# folders below $OUT and of limited size (three H/dp 15 runs with their timeseries were too large), so with
# OUTDIR=$OUT/NAME the summaries come back, and the timeseries where they fit.
# Those configs were resolved with the earlier scheme (alpha 0.003, coef_h 1.3, threshold 1.5); configs/paper's
# wave scheme is the variant "wave:sph.alpha_visc=0,sph.coef_h=1.6,sph.shifting.free_surface_threshold=1.9".
set -uo pipefail
o=${1:?output folder}; hdp=${2:?H/dp}; variants=${3:?variants}; budget=${4:-400}
export PYTHONUNBUFFERED=1
cfg=$PWD/benchmarks/results/gpu_flap_wc4_seal/sized_hdp$hdp/config.yaml
mkdir -p $o/runs
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader
start=$(date +%s)
for v in $variants; do
  tag=${v%%:*}; extra=${v#*:}; sets=()
  if [ $(( $(date +%s) - start )) -gt "$budget" ]; then echo "== $tag: budget reached, not started"; continue; fi
  if [ -n "$extra" ]; then IFS=, read -ra kv <<< "$extra"; for s in "${kv[@]}"; do sets+=(--set "$s"); done; fi
  echo "== $tag (H/dp $hdp) ${sets[*]}"
  python3 -m solver.cli run $cfg --device cuda --no-progress "${sets[@]}" --out $o/runs/$tag > $o/runs/$tag.log 2>&1
  python3 -c "import json,sys; s=json.load(open(sys.argv[1])); print('particles', s.get('particles'), 'steps', s['steps'], 'wall', round(s['wall_time_s'],1), 'P_e', s.get('mean_power_w'), 'theta', s.get('theta_amplitude_rad'), 'diverged', s.get('diverged'), s.get('divergence'))" $o/runs/$tag/summary.json
  rm -f $o/runs/$tag/particles_final.npz $o/runs/$tag/checkpoint.npz
done
tar czf $o/runs.tgz --exclude=timeseries.csv --exclude=vtk -C $o runs
tar czf $o/timeseries.tgz -C $o $(cd $o && ls runs/*/timeseries.csv 2>/dev/null)
