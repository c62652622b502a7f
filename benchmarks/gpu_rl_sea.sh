#!/usr/bin/env bash
# Device calls of the learned-controller study beyond WC4's regular waves (one GPU, each stage under
# 10 minutes; the small result files go to OUTDIR):
#   bash benchmarks/gpu_rl_sea.sh waves OUTDIR   the JONSWAP sea (WC4's Hm0 and Tp, seed 1) in the empty
#                                                sized tank at the training dp: Hm0 and Tp at the structure
#   bash benchmarks/gpu_rl_sea.sh sea   OUTDIR   that sea with one flap: best-constant search, SAC for
#                                                TRAIN_LIMIT_S seconds (default 270), then compare
#   bash benchmarks/gpu_rl_sea.sh dual  OUTDIR   WC4, two flaps one wavelength apart: best constant,
#                                                linear optimum and best switched controller compared
set -uo pipefail
stage=${1:?stage}; out=${2:?output folder}
mkdir -p "$out"
export PYTHONUNBUFFERED=1
SEA="--set waves.kind=jonswap --set waves.order=1 --set waves.seed=1"
S1="configs/paper/wc4.yaml --set flaps.count=1 --set waves.height_over_dp=4.9 $SEA"
D2="configs/paper/wc4.yaml --set flaps.count=2 --set flaps.spacing_wavelengths=1.0 --set waves.height_over_dp=4.9"
C="--device cuda --cache-dir runs/cache"
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader | tee "$out/gpu.txt"
quiet() { tr '\r' '\n' | grep -v "^Module" ; }
case $stage in
  waves)
    python3 -m solver.cli run configs/paper/wc4.yaml --set flaps.count=0 --set waves.height_over_dp=4.9 $SEA \
      --set run.duration_s=32 --device cuda --out runs/sea_waves 2>&1 | quiet | tail -15
    python3 - <<'PY' | tee "$out/sea_waves.txt"
import json
s = json.load(open("runs/sea_waves/summary.json"))
w = s.get("waves", s)
keys = ("hm0_structure_m", "hm0_error", "tp_structure_s", "hm0_structure_volume_m", "hm0_error_volume", "analysis_window_s", "analysis_note")
def find(d):
    if isinstance(d, dict):
        if "hm0_structure_m" in d or "analysis_note" in d:
            return d
        for v in d.values():
            r = find(v)
            if r: return r
print(json.dumps({k: v for k, v in (find(s) or {}).items() if k in keys}, indent=1))
PY
    cp runs/sea_waves/summary.json "$out/sea_waves_summary.json" ;;
  sea)
    python3 -m agents.cli search $S1 $C --count 24 --out runs/search/sea 2>&1 | quiet | tail -6
    cp runs/search/sea/search.json "$out/sea_search.json"
    timeout -s TERM ${TRAIN_LIMIT_S:-270} python3 -m agents.cli train $S1 $C --algo sac --num-envs 64 --timesteps 80000 \
      --seed 0 --torch-device cuda --out runs/train/sea_sac --no-progress 2>&1 | quiet | tail -8
    cp runs/train/sea_sac/summary.json "$out/sea_train_summary.json" 2>/dev/null
    cp runs/train/sea_sac/progress*.csv "$out/" 2>/dev/null
    python3 -m agents.cli compare configs/paper/wc4.yaml $C --policy runs/train/sea_sac --policy best-constant \
      --count 24 --policy linear-optimum --policy best-switched --out runs/compare/sea_sac 2>&1 | quiet | tail -10
    cp runs/compare/sea_sac/summary.json "$out/sea_compare_summary.json"
    cp runs/compare/sea_sac/energy.png "$out/sea_energy.png" ;;
  dual)
    python3 -m agents.cli compare $D2 $C --policy best-constant --count 24 --policy linear-optimum \
      --policy best-switched --out runs/compare/dual 2>&1 | quiet | tail -10
    cp runs/compare/dual/summary.json "$out/dual_compare_summary.json"
    cp runs/compare/dual/controllers.png "$out/dual_controllers.png" ;;
esac
exit 0
